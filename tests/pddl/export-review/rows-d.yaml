domain: rows
functions:
  x: []
  y: []
  z: []
actions:
  sx:
    precondition: x + y + z < 1000
    effect: x := 150
  sy:
    precondition: x + y + z < 1000
    effect: y := 150
  sz:
    precondition: x + y + z < 1000
    effect: z := 150
