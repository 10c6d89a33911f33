# Bridge and torch: at most two people cross at a time, with the one torch;
# a crossing takes as long as the slower walker.
domain: bridge-and-torch
types: [person, side]
predicates:
  at: [person, side]
  torch-at: [side]
  opposite: [side, side]
functions:
  time: [person]    # minutes to cross, static
actions:
  cross-alone:
    parameters: {a: person, from: side, to: side}
    precondition:
      - torch-at(?from)
      - at(?a, ?from)
      - opposite(?from, ?to)
    effect:
      - not torch-at(?from)
      - torch-at(?to)
      - not at(?a, ?from)
      - at(?a, ?to)
    cost: time(?a)
  cross-together:
    parameters: {a: person, b: person, from: side, to: side}
    precondition:
      - torch-at(?from)
      - at(?a, ?from)
      - at(?b, ?from)
      - opposite(?from, ?to)
      # each pair once: the faster walker is ?a
      - time(?a) < time(?b) or (time(?a) = time(?b) and ?a != ?b)
    effect:
      - not torch-at(?from)
      - torch-at(?to)
      - not at(?a, ?from)
      - not at(?b, ?from)
      - at(?a, ?to)
      - at(?b, ?to)
    cost: max(time(?a), time(?b))
