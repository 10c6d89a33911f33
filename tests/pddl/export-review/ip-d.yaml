domain: stairs
predicates:
  on: [int]
  broken: [int]
numbers: {top: 6}
actions:
  step:
    parameters: {i: 0..top, j: 0..top}
    precondition:
      - on(?i)
      - ?j = ?i + 1 or ?j = ?i + 2
      - not broken(?j)
    effect:
      - not on(?i)
      - on(?j)
