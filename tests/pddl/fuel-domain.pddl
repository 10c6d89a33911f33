; Integer numeric fluents: a truck burns (distance ?a ?b) units of fuel per drive and refuels to its capacity.
(define (domain fuel)
  (:requirements :typing :numeric-fluents)
  (:types place)
  (:predicates (at ?p - place) (depot ?p - place) (road ?a ?b - place))
  (:functions (fuel) (capacity) (distance ?a ?b - place) - number)
  (:action drive
    :parameters (?from ?to - place)
    :precondition (and (at ?from) (road ?from ?to) (>= (fuel) (distance ?from ?to)))
    :effect (and (not (at ?from)) (at ?to) (decrease (fuel) (distance ?from ?to))))
  (:action refuel
    :parameters (?p - place)
    :precondition (and (at ?p) (depot ?p) (< (fuel) (capacity)))
    :effect (assign (fuel) (capacity))))
