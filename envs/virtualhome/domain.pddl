; virtualhome: VirtualHome's properties, states and actions in lower snake case (NeSyC appendix B.2).
; Properties are statics (GRABBABLE -> grabbable, CAN_OPEN -> can_open, HAS_SWITCH -> has_switch, ...);
; states are fluents (CLOSED -> closed, ON -> switched_on, SITTING -> sitting, DIRTY -> dirty, ...).
; Actions whose names start with ev_ are exogenous events (low and high settings).
(define (domain virtualhome)
  (:requirements :strips :typing :negative-preconditions :equality :conditional-effects)
  (:types thing room)
  (:predicates
    (grabbable ?x - thing) (can_open ?x - thing) (has_switch ?x - thing) (sittable ?x - thing)
    (surface ?x - thing) (container ?x - thing) (drinkable ?x - thing) (has_plug ?x - thing)
    (lookable ?x - thing) (washer ?x - thing) (in_room ?x - thing ?r - room)
    (close_to ?x - thing) (holding ?x - thing) (hand_empty) (on ?x - thing ?s - thing)
    (inside ?x - thing ?c - thing) (closed ?x - thing) (switched_on ?x - thing) (plugged_in ?x - thing)
    (sitting) (sitting_on ?s - thing) (dirty ?x - thing) (locked ?x - thing))

  (:action walk
    :parameters (?x - thing)
    :precondition (and (not (grabbable ?x)) (not (sitting)) (not (close_to ?x)))
    :effect (and (close_to ?x)
                 (forall (?y - thing) (when (and (close_to ?y) (not (holding ?y)) (not (on ?y ?x)) (not (inside ?y ?x)))
                                       (not (close_to ?y))))
                 (forall (?y - thing) (when (on ?y ?x) (close_to ?y)))
                 (forall (?y - thing) (when (and (inside ?y ?x) (not (closed ?x))) (close_to ?y)))))
  (:action grab
    :parameters (?x - thing)
    :precondition (and (grabbable ?x) (close_to ?x) (hand_empty) (not (sitting)))
    :effect (and (holding ?x) (not (hand_empty))
                 (forall (?s - thing) (when (on ?x ?s) (not (on ?x ?s))))
                 (forall (?c - thing) (when (inside ?x ?c) (not (inside ?x ?c))))))
  (:action open
    :parameters (?x - thing)
    :precondition (and (can_open ?x) (close_to ?x) (closed ?x))
    :effect (and (not (closed ?x)) (forall (?y - thing) (when (inside ?y ?x) (close_to ?y)))))
  (:action close
    :parameters (?x - thing)
    :precondition (and (can_open ?x) (close_to ?x) (not (closed ?x)))
    :effect (and (closed ?x) (forall (?y - thing) (when (inside ?y ?x) (not (close_to ?y))))))
  (:action put_back
    :parameters (?x - thing ?s - thing)
    :precondition (and (holding ?x) (surface ?s) (close_to ?s))
    :effect (and (on ?x ?s) (hand_empty) (not (holding ?x))))
  (:action put_in
    :parameters (?x - thing ?c - thing)
    :precondition (and (holding ?x) (container ?c) (close_to ?c) (not (closed ?c)))
    :effect (and (inside ?x ?c) (hand_empty) (not (holding ?x))))
  (:action switch_on
    :parameters (?x - thing)
    :precondition (and (has_switch ?x) (close_to ?x) (not (switched_on ?x)))
    :effect (switched_on ?x))
  (:action switch_off
    :parameters (?x - thing)
    :precondition (and (has_switch ?x) (close_to ?x) (switched_on ?x))
    :effect (not (switched_on ?x)))
  (:action sit
    :parameters (?s - thing)
    :precondition (and (sittable ?s) (close_to ?s) (not (sitting)))
    :effect (and (sitting) (sitting_on ?s)))
  (:action stand_up
    :parameters ()
    :precondition (sitting)
    :effect (and (not (sitting)) (forall (?s - thing) (when (sitting_on ?s) (not (sitting_on ?s))))))
  (:action look_at
    :parameters (?x - thing)
    :precondition (and (lookable ?x) (close_to ?x))
    :effect (and))
  (:action drink
    :parameters (?x - thing)
    :precondition (and (drinkable ?x) (holding ?x))
    :effect (dirty ?x))
  (:action wash
    :parameters (?x - thing ?s - thing)
    :precondition (and (holding ?x) (dirty ?x) (washer ?s) (close_to ?s))
    :effect (not (dirty ?x)))
  (:action plug_in
    :parameters (?x - thing)
    :precondition (and (has_plug ?x) (close_to ?x) (not (plugged_in ?x)))
    :effect (plugged_in ?x))
  (:action unlock
    :parameters (?x - thing)
    :precondition (and (can_open ?x) (close_to ?x) (locked ?x))
    :effect (not (locked ?x)))

  (:action ev_switch_off
    :parameters (?x - thing)
    :precondition (and (has_switch ?x) (switched_on ?x) (not (close_to ?x)))
    :effect (not (switched_on ?x)))
  (:action ev_close
    :parameters (?x - thing)
    :precondition (and (can_open ?x) (not (closed ?x)) (not (close_to ?x)))
    :effect (closed ?x))
  (:action ev_move
    :parameters (?y - thing ?from - thing ?to - thing)
    :precondition (and (grabbable ?y) (on ?y ?from) (surface ?to) (not (= ?from ?to))
                       (not (close_to ?from)) (not (close_to ?to)))
    :effect (and (on ?y ?to) (not (on ?y ?from)))))
