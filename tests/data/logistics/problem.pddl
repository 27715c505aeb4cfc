; Two cities, each with an airport and one other location; one truck per city, one airplane.
(define (problem logistics-2-2)
  (:domain logistics)
  (:objects cit1 cit2 - city
            apt1 apt2 - airport
            pos1 pos2 - location
            tru1 tru2 - truck
            apn1 - airplane
            obj1 obj2 - package)
  (:init (in-city apt1 cit1) (in-city pos1 cit1) (in-city apt2 cit2) (in-city pos2 cit2)
         (at tru1 pos1) (at tru2 apt2) (at apn1 apt2)
         (at obj1 pos1) (at obj2 apt2))
  (:goal (and (at obj1 pos2) (at obj2 pos1))))
