(define (problem depot-1)
  (:domain depot)
  (:objects dep0 - depot dist0 - distributor tr0 - truck pal0 pal1 - pallet cr0 cr1 - crate
            h0 h1 - hoist)
  (:init (at pal0 dep0) (clear cr1) (at pal1 dist0) (clear pal1) (at tr0 dist0)
         (at h0 dep0) (available h0) (at h1 dist0) (available h1)
         (at cr0 dep0) (on cr0 pal0) (at cr1 dep0) (on cr1 cr0))
  (:goal (and (on cr0 pal1) (on cr1 cr0))))
