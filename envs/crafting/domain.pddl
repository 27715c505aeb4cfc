; crafting: PDDLGym's Minecraft (NeSyC appendix B.3), with its types moveable, static and agent.
; Actions whose names start with ev_ are exogenous events (low and high settings).
(define (domain crafting)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types moveable static agent)
  (:constants steve - agent)
  (:predicates
    (isgrass ?o - moveable) (islog ?o - moveable) (isplanks ?o - moveable)
    (at ?o - moveable ?l - static) (agentat ?l - static) (inventory ?o - moveable)
    (equipped ?o - moveable ?a - agent) (handsfree ?a - agent) (hypothetical ?o - moveable))

  (:action move
    :parameters (?a - agent ?from - static ?to - static)
    :precondition (and (agentat ?from) (not (= ?from ?to)))
    :effect (and (agentat ?to) (not (agentat ?from))))
  (:action pick
    :parameters (?a - agent ?o - moveable ?l - static)
    :precondition (and (at ?o ?l) (agentat ?l))
    :effect (and (inventory ?o) (not (at ?o ?l))))
  (:action equip
    :parameters (?a - agent ?o - moveable)
    :precondition (and (inventory ?o) (handsfree ?a))
    :effect (and (equipped ?o ?a) (not (handsfree ?a)) (not (inventory ?o))))
  (:action recall
    :parameters (?a - agent ?o - moveable)
    :precondition (equipped ?o ?a)
    :effect (and (inventory ?o) (handsfree ?a) (not (equipped ?o ?a))))
  (:action craftplank
    :parameters (?a - agent ?o - moveable ?log - moveable)
    :precondition (and (hypothetical ?o) (islog ?log) (inventory ?log))
    :effect (and (isplanks ?o) (inventory ?o) (not (hypothetical ?o)) (not (islog ?log))
                 (not (inventory ?log))))

  (:action ev_drift
    :parameters (?o - moveable ?from - static ?to - static)
    :precondition (and (at ?o ?from) (not (= ?from ?to)) (not (agentat ?from)) (not (agentat ?to)))
    :effect (and (at ?o ?to) (not (at ?o ?from))))
  (:action ev_unequip
    :parameters (?a - agent ?o - moveable)
    :precondition (equipped ?o ?a)
    :effect (and (inventory ?o) (handsfree ?a) (not (equipped ?o ?a)))))
