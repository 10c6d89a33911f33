# 4 disks on the left peg, d1 the smallest; move them all to the right peg.
problem: hanoi-4
domain: hanoi
objects:
  disk: [d1, d2, d3, d4]
  peg: [left, middle, right]
init:
  - size(d1) = 1
  - size(d2) = 2
  - size(d3) = 3
  - size(d4) = 4
  - size(left) = 5
  - size(middle) = 5
  - size(right) = 5
  - on(d1, d2)
  - on(d2, d3)
  - on(d3, d4)
  - on(d4, left)
  - clear(d1)
  - clear(middle)
  - clear(right)
goal:
  - on(d1, d2)
  - on(d2, d3)
  - on(d3, d4)
  - on(d4, right)
