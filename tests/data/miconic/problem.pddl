; Four floors f0 < f1 < f2 < f3 (above is the full order), four passengers; p0 and p3 share an origin,
; p1 and p3 a destination, so no floor determines a single passenger.
(define (problem miconic-4-4)
  (:domain miconic)
  (:objects f0 f1 f2 f3 - floor
            p0 p1 p2 p3 - passenger)
  (:init (above f0 f1) (above f0 f2) (above f0 f3) (above f1 f2) (above f1 f3) (above f2 f3)
         (origin p0 f1) (destin p0 f3)
         (origin p1 f3) (destin p1 f0)
         (origin p2 f2) (destin p2 f1)
         (origin p3 f1) (destin p3 f0)
         (lift-at f0))
  (:goal (and (served p0) (served p1) (served p2) (served p3))))
