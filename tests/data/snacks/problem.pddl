(define (problem snacks-two-tables)
  (:domain snacks)
  (:objects ann bob - child b1 b2 - bread f1 f2 - filling s1 s2 - sandwich t1 t2 - tray
            table1 table2 - place)
  (:init (bread_at_kitchen b1) (bread_at_kitchen b2) (filling_at_kitchen f1) (filling_at_kitchen f2)
         (no_sandwich s1) (no_sandwich s2) (at t1 kitchen) (at t2 kitchen)
         (waiting ann table1) (waiting bob table2))
  (:goal (and (served ann) (served bob))))
