; Sokoban, typed STRIPS after the IPC-2008 sequential domain (without action costs): the robot walks
; onto clear cells and pushes one stone at a time; a stone pushed onto a goal cell is at-goal.
(define (domain sokoban)
  (:requirements :strips :typing)
  (:types location direction stone)
  (:predicates (clear ?l - location)
               (at-robot ?l - location)
               (at ?s - stone ?l - location)
               (at-goal ?s - stone)
               (is-goal ?l - location)
               (is-nongoal ?l - location)
               (move-dir ?from - location ?to - location ?dir - direction))
  (:action move
    :parameters (?from - location ?to - location ?dir - direction)
    :precondition (and (at-robot ?from) (clear ?to) (move-dir ?from ?to ?dir))
    :effect (and (not (at-robot ?from)) (at-robot ?to) (not (clear ?to)) (clear ?from)))
  (:action push-to-nongoal
    :parameters (?s - stone ?ppos - location ?from - location ?to - location ?dir - direction)
    :precondition (and (at-robot ?ppos) (at ?s ?from) (clear ?to) (move-dir ?ppos ?from ?dir)
                       (move-dir ?from ?to ?dir) (is-nongoal ?to))
    :effect (and (not (at-robot ?ppos)) (at-robot ?from) (not (at ?s ?from)) (at ?s ?to)
                 (not (clear ?to)) (clear ?ppos) (not (at-goal ?s))))
  (:action push-to-goal
    :parameters (?s - stone ?ppos - location ?from - location ?to - location ?dir - direction)
    :precondition (and (at-robot ?ppos) (at ?s ?from) (clear ?to) (move-dir ?ppos ?from ?dir)
                       (move-dir ?from ?to ?dir) (is-goal ?to))
    :effect (and (not (at-robot ?ppos)) (at-robot ?from) (not (at ?s ?from)) (at ?s ?to)
                 (not (clear ?to)) (clear ?ppos) (at-goal ?s))))
