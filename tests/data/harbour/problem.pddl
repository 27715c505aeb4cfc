; The goal comes before the init, the name is a number and the metric asks for cheap plans.
(define (problem 42)
  (:domain harbour-freight)
  (:objects North South East - HARBOUR Ferry - boat C1 C2 - crate)
  (:goal (and (crate-at c1 south) (crate-at C2 east)))
  (:init (boat-at ferry north) (crate-at c1 North) (crate-at c2 north)
         (isdeep north) (isDeep south) (IsDeep east)
         (= (total-cost) 0))
  (:metric minimize (total-cost)))
