domain: nb5
numbers: {unused: 5000}
functions:
  x: []
actions:
  inc:
    precondition: x < 5
    effect: x += 1
constraints:
  cap: always x <= 100
