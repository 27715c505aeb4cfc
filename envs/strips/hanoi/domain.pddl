; Towers of Hanoi: a disc moves onto a peg or a larger disc; both must be clear.
(define (domain hanoi)
  (:requirements :strips)
  (:predicates (clear ?x) (on ?x ?y) (smaller ?x ?y) (disc ?x))
  (:action move
    :parameters (?disc ?from ?to)
    :precondition (and (disc ?disc) (smaller ?to ?disc) (on ?disc ?from) (clear ?disc) (clear ?to))
    :effect (and (clear ?from) (on ?disc ?to) (not (on ?disc ?from)) (not (clear ?to)))))
