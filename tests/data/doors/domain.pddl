; Rooms with doors: a door adjoins two rooms (static door-of, no direction), so moving needs
; (not (= ?from ?to)); a locked door must be unlocked with the key that fits it; keys cannot be picked up
; in a dark room. Negative preconditions: (not (locked ?d)), (not (dark ?r)), (not (= ?from ?to)).
(define (domain doors)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types room door key)
  (:predicates (door-of ?d - door ?r - room)
               (fits ?k - key ?d - door)
               (at ?r - room)
               (locked ?d - door)
               (dark ?r - room)
               (key-at ?k - key ?r - room)
               (holding ?k - key)
               (handfree))
  (:action move
    :parameters (?from - room ?to - room ?d - door)
    :precondition (and (at ?from) (door-of ?d ?from) (door-of ?d ?to) (not (= ?from ?to))
                       (not (locked ?d)))
    :effect (and (at ?to) (not (at ?from))))
  (:action unlock
    :parameters (?d - door ?k - key ?r - room)
    :precondition (and (at ?r) (door-of ?d ?r) (holding ?k) (fits ?k ?d) (locked ?d))
    :effect (not (locked ?d)))
  (:action lock
    :parameters (?d - door ?k - key ?r - room)
    :precondition (and (at ?r) (door-of ?d ?r) (holding ?k) (fits ?k ?d) (not (locked ?d)))
    :effect (locked ?d))
  (:action light
    :parameters (?r - room)
    :precondition (and (at ?r) (dark ?r))
    :effect (not (dark ?r)))
  (:action pickup
    :parameters (?k - key ?r - room)
    :precondition (and (at ?r) (key-at ?k ?r) (handfree) (not (dark ?r)))
    :effect (and (holding ?k) (not (key-at ?k ?r)) (not (handfree))))
  (:action drop
    :parameters (?k - key ?r - room)
    :precondition (and (at ?r) (holding ?k))
    :effect (and (key-at ?k ?r) (handfree) (not (holding ?k)))))
