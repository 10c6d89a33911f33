# Tower of Hanoi: move a disk that has nothing on it onto a clear peg or a
# larger disk. Sizes are static numbers given by the problem (pegs are the
# largest), so 'size(?d) < size(?to)' is decided at grounding time.
domain: hanoi
types:
  place: object
  disk: place
  peg: place
predicates:
  on: [disk, place]
  clear: [place]
functions:
  size: [place]     # static: no action changes it
actions:
  move:
    parameters: {d: disk, from: place, to: place}
    precondition:
      - on(?d, ?from)
      - clear(?d)
      - clear(?to)
      - size(?d) < size(?to)
    effect:
      - not on(?d, ?from)
      - on(?d, ?to)
      - not clear(?to)
      - clear(?from)
