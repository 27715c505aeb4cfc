(define (problem tyreworld-1)
  (:domain tyreworld)
  (:objects wrench1 - wrench jack1 - jack pump1 - pump the-hub1 - hub nuts1 - nut boot - container
            r1 w1 - wheel)
  (:init (in jack1 boot) (in pump1 boot) (in wrench1 boot) (unlocked boot) (closed boot) (intact w1)
         (in w1 boot) (not-inflated w1) (on r1 the-hub1) (on-ground the-hub1) (tight nuts1 the-hub1)
         (fastened the-hub1))
  (:goal (and (on w1 the-hub1) (inflated w1) (tight nuts1 the-hub1) (in r1 boot) (closed boot))))
