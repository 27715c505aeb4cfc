; Sliding-tile puzzle: a tile next to the blank slides into it.
(define (domain npuzzle)
  (:requirements :strips :typing)
  (:types tile position)
  (:predicates (at ?t - tile ?p - position) (blank ?p - position) (neighbor ?p1 ?p2 - position))
  (:action slide
    :parameters (?t - tile ?from ?to - position)
    :precondition (and (at ?t ?from) (blank ?to) (neighbor ?from ?to))
    :effect (and (at ?t ?to) (blank ?from) (not (at ?t ?from)) (not (blank ?to)))))
