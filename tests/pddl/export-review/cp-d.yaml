domain: computed
predicates:
  mark: [int]
functions:
  x: []
actions:
  go:
    parameters: {n: 0..3}
    precondition: x = ?n and ?n < 3
    effect:
      - x += 1
      - mark(?n + 1)
