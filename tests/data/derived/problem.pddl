(define (problem two-rooms) (:domain rooms)
  (:objects ann - person hall study - room)
  (:init (in ann hall))
  (:goal (in ann study)))
