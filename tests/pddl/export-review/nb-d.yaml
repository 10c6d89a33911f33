domain: nb
functions:
  x: []
numbers:
  big: 1000
actions:
  inc:
    precondition: x < 5
    effect: x += 1
constraints:
  cap: always x <= big
