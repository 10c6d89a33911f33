domain: dbl
types: [ctr]
functions:
  v: [ctr]
actions:
  move:
    parameters: {a: ctr, b: ctr}
    precondition: v(?a) > 0 and v(?b) < 3
    effect:
      - v(?a) -= 1
      - v(?b) += 1
