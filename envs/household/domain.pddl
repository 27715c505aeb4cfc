; household: an ALFWorld-like kitchen/living-room/bedroom/bathroom world (NeSyC appendix B.1).
; Actions whose names start with drift_ are exogenous events (low and high settings), never agent commands.
(define (domain household)
  (:requirements :strips :typing :negative-preconditions :equality :conditional-effects)
  (:types receptacle item)
  (:predicates
    ; receptacle properties (static)
    (openable ?r - receptacle) (container ?r - receptacle) (pluggable ?r - receptacle)
    (can_heat ?r - receptacle) (can_cool ?r - receptacle) (can_clean ?r - receptacle)
    (above ?a - receptacle ?b - receptacle) (next_to ?a - receptacle ?b - receptacle)
    ; object properties (static)
    (pickupable ?o - item) (heatable ?o - item) (coolable ?o - item) (cleanable ?o - item)
    (sliceable ?o - item) (toggleable ?o - item) (sharp ?o - item)
    ; fluents
    (robot_at ?r - receptacle) (at ?o - item ?r - receptacle) (holding ?o - item) (hand_empty)
    (is_closed ?r - receptacle) (is_locked ?r - receptacle) (is_plugged_in ?r - receptacle)
    (is_hot ?o - item) (is_cool ?o - item) (is_clean ?o - item) (is_sliced ?o - item) (is_on ?o - item))

  (:action go_to
    :parameters (?r - receptacle)
    :precondition (not (robot_at ?r))
    :effect (and (robot_at ?r) (forall (?x - receptacle) (when (robot_at ?x) (not (robot_at ?x))))))
  (:action open
    :parameters (?r - receptacle)
    :precondition (and (openable ?r) (robot_at ?r) (is_closed ?r))
    :effect (not (is_closed ?r)))
  (:action close
    :parameters (?r - receptacle)
    :precondition (and (openable ?r) (robot_at ?r) (not (is_closed ?r)))
    :effect (is_closed ?r))
  (:action pick_up
    :parameters (?o - item ?r - receptacle)
    :precondition (and (pickupable ?o) (at ?o ?r) (robot_at ?r) (hand_empty) (not (is_closed ?r)))
    :effect (and (holding ?o) (not (at ?o ?r)) (not (hand_empty))))
  (:action put
    :parameters (?o - item ?r - receptacle)
    :precondition (and (holding ?o) (robot_at ?r) (not (is_closed ?r)))
    :effect (and (at ?o ?r) (hand_empty) (not (holding ?o))))
  (:action heat
    :parameters (?o - item ?r - receptacle)
    :precondition (and (heatable ?o) (can_heat ?r) (holding ?o) (robot_at ?r))
    :effect (and (is_hot ?o) (not (is_cool ?o))))
  (:action cool
    :parameters (?o - item ?r - receptacle)
    :precondition (and (coolable ?o) (can_cool ?r) (holding ?o) (robot_at ?r))
    :effect (and (is_cool ?o) (not (is_hot ?o))))
  (:action clean
    :parameters (?o - item ?r - receptacle)
    :precondition (and (cleanable ?o) (can_clean ?r) (holding ?o) (robot_at ?r))
    :effect (is_clean ?o))
  (:action slice
    :parameters (?o - item ?k - item ?r - receptacle)
    :precondition (and (sliceable ?o) (sharp ?k) (holding ?k) (at ?o ?r) (robot_at ?r))
    :effect (is_sliced ?o))
  (:action toggle_on
    :parameters (?l - item ?r - receptacle)
    :precondition (and (toggleable ?l) (at ?l ?r) (robot_at ?r) (not (is_on ?l)))
    :effect (is_on ?l))
  (:action toggle_off
    :parameters (?l - item ?r - receptacle)
    :precondition (and (toggleable ?l) (at ?l ?r) (robot_at ?r) (is_on ?l))
    :effect (not (is_on ?l)))
  (:action examine
    :parameters (?o - item)
    :precondition (holding ?o)
    :effect (and))
  (:action inspect
    :parameters (?r - receptacle)
    :precondition (robot_at ?r)
    :effect (and))
  (:action unlock
    :parameters (?r - receptacle)
    :precondition (and (openable ?r) (robot_at ?r) (is_locked ?r))
    :effect (not (is_locked ?r)))
  (:action plug_in
    :parameters (?r - receptacle)
    :precondition (and (pluggable ?r) (robot_at ?r) (not (is_plugged_in ?r)))
    :effect (is_plugged_in ?r))

  (:action drift_move
    :parameters (?o - item ?from - receptacle ?to - receptacle)
    :precondition (and (pickupable ?o) (at ?o ?from) (not (= ?from ?to)) (not (robot_at ?from))
                       (not (robot_at ?to)) (not (is_closed ?from)) (not (is_closed ?to)))
    :effect (and (at ?o ?to) (not (at ?o ?from))))
  (:action drift_close
    :parameters (?r - receptacle)
    :precondition (and (openable ?r) (not (is_closed ?r)) (not (robot_at ?r)))
    :effect (is_closed ?r))
  (:action drift_switch_off
    :parameters (?l - item ?r - receptacle)
    :precondition (and (toggleable ?l) (is_on ?l) (at ?l ?r) (not (robot_at ?r)))
    :effect (not (is_on ?l))))
