domain: counter
functions:
  x: []
numbers:
  top: 10
actions:
  inc:
    precondition: x < top
    effect: x += 1
  double:
    precondition: x * 2 <= top
    effect: x := x * 2
  dec:
    precondition: x > 0
    effect: x -= 1
