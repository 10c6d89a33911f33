# 3 missionaries and 3 cannibals, a boat for 2.
problem: missionaries-3-3-boat-2
domain: missionaries-and-cannibals
objects:
  bank: [left, right]
numbers:
  capacity: 2
init:
  - boat-at(left)
  - opposite(left, right)
  - opposite(right, left)
  - missionaries(left) = 3
  - cannibals(left) = 3
  - missionaries(right) = 0
  - cannibals(right) = 0
goal:
  - missionaries(right) = 3
  - cannibals(right) = 3
