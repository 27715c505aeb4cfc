; Peg solitaire (STRIPS): a peg jumps over a neighbour in line into a free hole; the jumped peg is removed.
(define (domain pegsol)
  (:requirements :strips :typing)
  (:types location)
  (:predicates (in-line ?x ?y ?z - location) (occupied ?l - location) (free ?l - location))
  (:action jump
    :parameters (?from ?over ?to - location)
    :precondition (and (in-line ?from ?over ?to) (occupied ?from) (occupied ?over) (free ?to))
    :effect (and (not (occupied ?from)) (not (occupied ?over)) (not (free ?to))
                 (free ?from) (free ?over) (occupied ?to))))
