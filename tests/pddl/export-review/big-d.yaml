domain: bigrange
predicates:
  seen: [int]
actions:
  look:
    parameters: {k: 0..300}
    effect: seen(?k)
