; Boats that carry crates between harbours, with action costs and names in mixed case
; (PDDL is case-insensitive: isDeep and ISDEEP are one predicate, Harbour and harbour one type).
(define (domain Harbour-Freight)
  (:requirements :strips :typing :negative-preconditions :action-costs)
  (:types Harbour Boat Crate - object)
  (:predicates (boat-at ?b - Boat ?h - Harbour) (crate-at ?c - Crate ?h - harbour)
               (in ?c - crate ?b - boat) (isDeep ?h - harbour) (loaded ?b - boat))
  (:functions (total-cost) - number)
  (:action Sail
    :parameters (?b - boat ?from ?to - harbour)
    :precondition (and (Boat-At ?b ?from) (ISDEEP ?to))
    :effect (and (not (boat-at ?b ?from)) (boat-at ?b ?to) (increase (total-cost) 3)))
  (:action Load
    :parameters (?c - crate ?b - boat ?h - harbour)
    :precondition (and (crate-at ?c ?h) (boat-at ?b ?h) (not (loaded ?b)))
    :effect (and (not (crate-at ?c ?h)) (in ?c ?b) (loaded ?b) (increase (total-cost) 1)))
  (:action unload
    :parameters (?c - crate ?b - boat ?h - harbour)
    :precondition (and (in ?c ?b) (boat-at ?b ?h))
    :effect (and (not (in ?c ?b)) (not (loaded ?b)) (crate-at ?c ?h) (increase (total-cost) 1))))
