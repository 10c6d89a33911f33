domain: Cases
types: [Box, box]
predicates:
  at: [Box]
  At: [box]
actions:
  go:
    parameters: {x: Box, y: box}
    precondition: at(?x)
    effect:
      - At(?y)
      - not at(?x)
