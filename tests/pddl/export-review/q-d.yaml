domain: two-counters
types: [ctr]
functions:
  v: [ctr]
numbers: {hi: 4}
actions:
  bump:
    parameters: {c: ctr, k: 1..2}
    precondition: v(?c) + ?k <= hi
    effect: v(?c) += ?k
constraints:
  apart: "forbid exists ?a ?b - ctr: ?a != ?b and v(?a) = v(?b)"
