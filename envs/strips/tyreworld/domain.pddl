; Tyreworld (Russell's flat tyre, STRIPS): fetch tools from the boot, jack up, swap and inflate the wheel.
(define (domain tyreworld)
  (:requirements :strips :typing)
  (:types obj hub nut - object wheel wrench jack pump - obj container)
  (:predicates (open ?x - container) (closed ?x - container) (have ?x - obj) (in ?x - obj ?y - container)
               (loose ?x - nut ?y - hub) (tight ?x - nut ?y - hub) (unlocked ?x - container)
               (on-ground ?x - hub) (not-on-ground ?x - hub) (inflated ?x - wheel) (not-inflated ?x - wheel)
               (fastened ?x - hub) (unfastened ?x - hub) (free ?x - hub) (on ?x - wheel ?y - hub)
               (intact ?x - wheel))
  (:action open
    :parameters (?x - container)
    :precondition (and (unlocked ?x) (closed ?x))
    :effect (and (open ?x) (not (closed ?x))))
  (:action close
    :parameters (?x - container)
    :precondition (open ?x)
    :effect (and (closed ?x) (not (open ?x))))
  (:action fetch
    :parameters (?x - obj ?y - container)
    :precondition (and (in ?x ?y) (open ?y))
    :effect (and (have ?x) (not (in ?x ?y))))
  (:action put-away
    :parameters (?x - obj ?y - container)
    :precondition (and (have ?x) (open ?y))
    :effect (and (in ?x ?y) (not (have ?x))))
  (:action loosen
    :parameters (?x - nut ?y - hub ?w - wrench)
    :precondition (and (have ?w) (tight ?x ?y) (on-ground ?y))
    :effect (and (loose ?x ?y) (not (tight ?x ?y))))
  (:action tighten
    :parameters (?x - nut ?y - hub ?w - wrench)
    :precondition (and (have ?w) (loose ?x ?y) (on-ground ?y))
    :effect (and (tight ?x ?y) (not (loose ?x ?y))))
  (:action jack-up
    :parameters (?y - hub ?j - jack)
    :precondition (and (on-ground ?y) (have ?j))
    :effect (and (not-on-ground ?y) (not (on-ground ?y)) (not (have ?j))))
  (:action jack-down
    :parameters (?x - hub ?j - jack)
    :precondition (not-on-ground ?x)
    :effect (and (on-ground ?x) (not (not-on-ground ?x)) (have ?j)))
  (:action undo
    :parameters (?x - nut ?y - hub ?w - wrench)
    :precondition (and (not-on-ground ?y) (fastened ?y) (have ?w) (loose ?x ?y))
    :effect (and (have ?x) (unfastened ?y) (not (fastened ?y)) (not (loose ?x ?y))))
  (:action do-up
    :parameters (?x - nut ?y - hub ?w - wrench)
    :precondition (and (have ?w) (unfastened ?y) (not-on-ground ?y) (have ?x))
    :effect (and (loose ?x ?y) (fastened ?y) (not (unfastened ?y)) (not (have ?x))))
  (:action remove-wheel
    :parameters (?x - wheel ?y - hub)
    :precondition (and (not-on-ground ?y) (on ?x ?y) (unfastened ?y))
    :effect (and (have ?x) (free ?y) (not (on ?x ?y))))
  (:action put-on-wheel
    :parameters (?x - wheel ?y - hub)
    :precondition (and (have ?x) (free ?y) (unfastened ?y) (not-on-ground ?y))
    :effect (and (on ?x ?y) (not (have ?x)) (not (free ?y))))
  (:action inflate
    :parameters (?x - wheel ?p - pump)
    :precondition (and (have ?p) (not-inflated ?x) (intact ?x))
    :effect (and (inflated ?x) (not (not-inflated ?x)))))
