(define (problem depot-2)
  (:domain depot)
  (:objects da - depot xa xb - distributor ta - truck pa pb pc - pallet ca cb cc - crate
            ha hb hc - hoist)
  (:init (at pa da) (at pb xa) (at pc xb) (clear pb) (clear cc) (clear cb) (at ta da)
         (at ha da) (available ha) (at hb xa) (available hb) (at hc xb) (available hc)
         (at ca da) (on ca pa) (at cc da) (on cc ca) (at cb xb) (on cb pc))
  (:goal (and (on ca pb) (on cc pc))))
