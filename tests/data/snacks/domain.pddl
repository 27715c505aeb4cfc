; A children's snack service in the style of the IPC childsnack domain, written for these tests.
; The tray parameter is ?t on purpose: T is also the time variable of the exported rules.
(define (domain snacks)
  (:requirements :strips :typing)
  (:types child bread filling sandwich tray place - object)
  (:constants kitchen - place)
  (:predicates
    (bread_at_kitchen ?b - bread) (filling_at_kitchen ?f - filling)
    (at_kitchen_sandwich ?s - sandwich) (no_sandwich ?s - sandwich)
    (ontray ?s - sandwich ?t - tray) (at ?t - tray ?p - place)
    (waiting ?c - child ?p - place) (served ?c - child))
  (:action make_sandwich
    :parameters (?s - sandwich ?b - bread ?f - filling)
    :precondition (and (bread_at_kitchen ?b) (filling_at_kitchen ?f) (no_sandwich ?s))
    :effect (and (not (bread_at_kitchen ?b)) (not (filling_at_kitchen ?f))
                 (at_kitchen_sandwich ?s) (not (no_sandwich ?s))))
  (:action put_on_tray
    :parameters (?s - sandwich ?t - tray)
    :precondition (and (at_kitchen_sandwich ?s) (at ?t kitchen))
    :effect (and (not (at_kitchen_sandwich ?s)) (ontray ?s ?t)))
  (:action move_tray
    :parameters (?t - tray ?p1 ?p2 - place)
    :precondition (at ?t ?p1)
    :effect (and (not (at ?t ?p1)) (at ?t ?p2)))
  (:action serve
    :parameters (?s - sandwich ?c - child ?t - tray ?p - place)
    :precondition (and (ontray ?s ?t) (waiting ?c ?p) (at ?t ?p))
    :effect (and (not (ontray ?s ?t)) (served ?c))))
