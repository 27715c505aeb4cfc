; Movie (IPC 1998): rewind the movie, reset the counter, and get one snack of each kind.
(define (domain movie)
  (:requirements :strips :typing)
  (:types chips dip pop cheese crackers)
  (:predicates (movie-rewound) (counter-at-two-hours) (counter-at-zero) (have-chips) (have-dip)
               (have-pop) (have-cheese) (have-crackers))
  (:action rewind-movie-2
    :parameters ()
    :precondition (counter-at-two-hours)
    :effect (movie-rewound))
  (:action rewind-movie
    :parameters ()
    :precondition (counter-at-zero)
    :effect (and (movie-rewound) (not (counter-at-zero))))
  (:action reset-counter
    :parameters ()
    :precondition (and)
    :effect (counter-at-zero))
  (:action get-chips :parameters (?x - chips) :precondition (and) :effect (have-chips))
  (:action get-dip :parameters (?x - dip) :precondition (and) :effect (have-dip))
  (:action get-pop :parameters (?x - pop) :precondition (and) :effect (have-pop))
  (:action get-cheese :parameters (?x - cheese) :precondition (and) :effect (have-cheese))
  (:action get-crackers :parameters (?x - crackers) :precondition (and) :effect (have-crackers)))
