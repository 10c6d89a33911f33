; Two cities, two packages: p1 goes from a post office in city 1 to one in city 2, p2 the other way.
(define (problem logistics-2)
  (:domain logistics)
  (:objects apn1 - airplane
            apt1 apt2 - airport
            pos1 pos2 - location
            cit1 cit2 - city
            tru1 tru2 - truck
            p1 p2 - package)
  (:init (at apn1 apt1)
         (at tru1 pos1) (at tru2 pos2)
         (at p1 pos1) (at p2 pos2)
         (in-city apt1 cit1) (in-city pos1 cit1)
         (in-city apt2 cit2) (in-city pos2 cit2))
  (:goal (and (at p1 pos2) (at p2 pos1))))
