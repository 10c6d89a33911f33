(define (domain missionaries)
  (:requirements :strips)
  (:predicates (ml ?n) (cl ?n) (boat-left) (boat-right) (load ?m ?c) (sum ?a ?b ?s) (safe ?m ?c))
  (:action cross-right
    :parameters (?m ?c ?dm ?dc ?m2 ?c2)
    :precondition (and (boat-left) (ml ?m) (cl ?c) (load ?dm ?dc) (sum ?m2 ?dm ?m) (sum ?c2 ?dc ?c)
                       (safe ?m2 ?c2))
    :effect (and (not (boat-left)) (boat-right) (not (ml ?m)) (ml ?m2) (not (cl ?c)) (cl ?c2)))
  (:action cross-left
    :parameters (?m ?c ?dm ?dc ?m2 ?c2)
    :precondition (and (boat-right) (ml ?m) (cl ?c) (load ?dm ?dc) (sum ?m ?dm ?m2) (sum ?c ?dc ?c2)
                       (safe ?m2 ?c2))
    :effect (and (not (boat-right)) (boat-left) (not (ml ?m)) (ml ?m2) (not (cl ?c)) (cl ?c2))))
