; A road a - b - c - d (3, 2 and 3 units, both ways), a tank of 5, depots at a and c, 3 units to start.
; Shortest plan, 5 steps: refuel at a (5), drive to b (2), to c (0), refuel at c (5), drive to d (2).
(define (problem fuel-1)
  (:domain fuel)
  (:objects a b c d - place)
  (:init (at a) (depot a) (depot c) (= (fuel) 3) (= (capacity) 5)
         (road a b) (road b a) (road b c) (road c b) (road c d) (road d c)
         (= (distance a b) 3) (= (distance b a) 3) (= (distance b c) 2) (= (distance c b) 2)
         (= (distance c d) 3) (= (distance d c) 3))
  (:goal (at d)))
