(define (problem mc-3-3) (:domain missionaries)
  (:objects n0 n1 n2 n3)
  (:init (boat-left) (ml n3) (cl n3) (load n0 n1) (load n0 n2) (load n1 n0) (load n1 n1) (load n2 n0) (sum n0 n0 n0) (sum n0 n1 n1) (sum n0 n2 n2) (sum n0 n3 n3) (sum n1 n0 n1) (sum n1 n1 n2) (sum n1 n2 n3) (sum n2 n0 n2) (sum n2 n1 n3) (sum n3 n0 n3) (safe n0 n0) (safe n0 n1) (safe n0 n2) (safe n0 n3) (safe n1 n1) (safe n2 n2) (safe n3 n0) (safe n3 n1) (safe n3 n2) (safe n3 n3))
  (:goal (and (ml n0) (cl n0) (boat-right))))
