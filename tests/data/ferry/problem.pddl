; Four ports on a line p1 - p2 - p3 - p4 (connected both ways), three cars.
(define (problem ferry-line-4)
  (:domain ferry)
  (:objects p1 p2 p3 p4 - port
            c1 c2 c3 - car)
  (:init (connected p1 p2) (connected p2 p1) (connected p2 p3) (connected p3 p2)
         (connected p3 p4) (connected p4 p3)
         (at-ferry p1) (empty-ferry)
         (at c1 p1) (at c2 p2) (at c3 p4))
  (:goal (and (at c1 p4) (at c2 p3) (at c3 p1))))
