; Three rooms in a row, r1 -d12- r2 -d23- r3, both doors locked; k1 opens d12, k2 opens d23; r2 is dark.
; Goal: be in r3 with d12 locked again (lock it from the r2 side, then fetch k2 in the dark room).
(define (problem doors-3)
  (:domain doors)
  (:objects r1 r2 r3 - room
            d12 d23 - door
            k1 k2 - key)
  (:init (door-of d12 r1) (door-of d12 r2) (door-of d23 r2) (door-of d23 r3)
         (fits k1 d12) (fits k2 d23)
         (at r1) (locked d12) (locked d23) (dark r2)
         (key-at k1 r1) (key-at k2 r2) (handfree))
  (:goal (and (at r3) (locked d12))))
