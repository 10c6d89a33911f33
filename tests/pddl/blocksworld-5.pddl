; Invert a tower of five: e on d on c on b on a  ->  a on b on c on d on e.
(define (problem blocks-5-invert)
  (:domain blocksworld)
  (:objects a b c d e)
  (:init (arm-empty) (on-table a) (on b a) (on c b) (on d c) (on e d) (clear e))
  (:goal (and (on a b) (on b c) (on c d) (on d e))))
