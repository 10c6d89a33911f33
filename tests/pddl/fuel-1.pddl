; A line a - b - c - d with 3 units between neighbours, a tank of 5 and depots at a and c:
; from 3 units the truck must refuel at a first and again at c: refuel, 3 drives, refuel, 1 drive... 5 steps (c - d: 3 drives in all, 2 refuels).
(define (problem fuel-1)
  (:domain fuel)
  (:objects a b c d - place)
  (:init (at a) (depot a) (depot c) (= (fuel) 3) (= (capacity) 5)
         (road a b) (road b a) (road b c) (road c b) (road c d) (road d c)
         (= (distance a b) 3) (= (distance b a) 3) (= (distance b c) 2) (= (distance c b) 2)
         (= (distance c d) 3) (= (distance d c) 3))
  (:goal (at d)))
