; Take the paper and the laptop to the office, leave the umbrella at home, come back with nothing inside.
(define (problem briefcase-1)
  (:domain briefcase)
  (:objects home office - location paper laptop umbrella - portable)
  (:init (is-at home) (at paper home) (at laptop home) (at umbrella home))
  (:goal (and (at paper office) (at laptop office) (at umbrella home) (is-at home)
              (forall (?x - portable) (not (in ?x))))))
