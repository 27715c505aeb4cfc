; A room is busy when someone is in it: a derived predicate, which nesyc refuses with a clear error.
(define (domain rooms)
  (:requirements :strips :typing :derived-predicates :negative-preconditions :existential-preconditions)
  (:types person room)
  (:predicates (in ?p - person ?r - room) (busy ?r - room))
  (:derived (busy ?r - room) (exists (?p - person) (in ?p ?r)))
  (:action enter
    :parameters (?p - person ?from ?to - room)
    :precondition (and (in ?p ?from) (not (busy ?to)))
    :effect (and (not (in ?p ?from)) (in ?p ?to))))
