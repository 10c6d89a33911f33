# Sorting blocks into bins with a planar arm. Two blocks that clash (say, a
# magnet and a compass) must never share a bin; moving a block costs the
# distance between the places, so the planner prefers the nearest bin.
domain: sorting
types: [block, place]
predicates:
  in: [block, place]         # where a block rests (the scene's placement)
  bin: [place]               # static: the places that count as bins
  clash: [block, block]      # static: these two may not share a bin
functions:
  distance: [place, place]   # static: the cost of moving a block between two places
actions:
  put:
    parameters: {b: block, from: place, to: place}
    precondition:
      - in(?b, ?from)
      - bin(?to)
      - ?from != ?to
    effect:
      - not in(?b, ?from)
      - in(?b, ?to)
    cost: distance(?from, ?to)
    skill: transfer(?b, ?from, ?to)
constraints:
  keep-apart: >
    forbid exists ?a ?b - block, ?x - place:
      clash(?a, ?b) and bin(?x) and in(?a, ?x) and in(?b, ?x)
