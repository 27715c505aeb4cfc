; Ferry (after the IPC ferry domain, typed), but the ferry sails only between adjacent ports: the static
; binary relation (connected ?from ?to) replaces not-eq, so the ports form a graph rather than a clique.
(define (domain ferry)
  (:requirements :strips :typing)
  (:types car port)
  (:predicates (connected ?from - port ?to - port)
               (at-ferry ?p - port)
               (at ?c - car ?p - port)
               (empty-ferry)
               (on ?c - car))
  (:action sail
    :parameters (?from - port ?to - port)
    :precondition (and (at-ferry ?from) (connected ?from ?to))
    :effect (and (at-ferry ?to) (not (at-ferry ?from))))
  (:action board
    :parameters (?c - car ?p - port)
    :precondition (and (at ?c ?p) (at-ferry ?p) (empty-ferry))
    :effect (and (on ?c) (not (at ?c ?p)) (not (empty-ferry))))
  (:action debark
    :parameters (?c - car ?p - port)
    :precondition (and (on ?c) (at-ferry ?p))
    :effect (and (at ?c ?p) (empty-ferry) (not (on ?c)))))
