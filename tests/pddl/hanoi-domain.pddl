; Towers of Hanoi: pegs and discs are both 'objects' that a disc can sit on.
(define (domain hanoi)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types disc peg - object)
  (:predicates (on ?x - disc ?y - object) (clear ?x - object) (smaller ?x - object ?y - disc))
  (:action move
    :parameters (?disc - disc ?from - object ?to - object)
    :precondition (and (not (= ?from ?to)) (smaller ?to ?disc) (on ?disc ?from) (clear ?disc) (clear ?to))
    :effect (and (clear ?from) (on ?disc ?to) (not (on ?disc ?from)) (not (clear ?to)))))
