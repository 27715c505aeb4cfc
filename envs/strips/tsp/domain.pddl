; Travelling salesman (STRIPS): move to a city not yet visited; the tour closes back at the start.
(define (domain tsp)
  (:requirements :strips :typing :negative-preconditions)
  (:types city)
  (:predicates (at ?c - city) (visited ?c - city) (road ?c1 ?c2 - city))
  (:action move
    :parameters (?from ?to - city)
    :precondition (and (at ?from) (road ?from ?to) (not (visited ?to)))
    :effect (and (at ?to) (visited ?to) (not (at ?from)))))
