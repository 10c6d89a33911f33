# 5 missionaries and 5 cannibals, a boat for 3.
problem: missionaries-5-5-boat-3
domain: missionaries-and-cannibals
objects:
  bank: [left, right]
numbers:
  capacity: 3
init:
  - boat-at(left)
  - opposite(left, right)
  - opposite(right, left)
  - missionaries(left) = 5
  - cannibals(left) = 5
  - missionaries(right) = 0
  - cannibals(right) = 0
goal:
  - missionaries(right) = 5
  - cannibals(right) = 5
