# 3 disks on the left peg, d1 the smallest; move them all to the right peg.
problem: hanoi-3
domain: hanoi
objects:
  disk: [d1, d2, d3]
  peg: [left, middle, right]
init:
  - size(d1) = 1
  - size(d2) = 2
  - size(d3) = 3
  - size(left) = 4
  - size(middle) = 4
  - size(right) = 4
  - on(d1, d2)
  - on(d2, d3)
  - on(d3, left)
  - clear(d1)
  - clear(middle)
  - clear(right)
goal:
  - on(d1, d2)
  - on(d2, d3)
  - on(d3, right)
