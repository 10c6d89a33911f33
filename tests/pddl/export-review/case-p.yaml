problem: cases
domain: Cases
objects: {Box: [A, B], box: [a, b]}
init:
  - at(A)
  - at(B)
goal: At(a) and At(b)
