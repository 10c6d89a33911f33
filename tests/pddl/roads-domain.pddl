; Driving on weighted roads (action costs): the cheapest route is not the one with the fewest roads.
(define (domain roads)
  (:requirements :typing :action-costs)
  (:types city)
  (:predicates (at ?c - city) (road ?a ?b - city) (visited ?c - city))
  (:functions (length ?a ?b - city) - number (total-cost) - number)
  (:action drive
    :parameters (?from ?to - city)
    :precondition (and (at ?from) (road ?from ?to))
    :effect (and (not (at ?from)) (at ?to) (visited ?to)
                 (increase (total-cost) (length ?from ?to)))))
