# The classic instance: everything starts on the left bank.
problem: default
domain: river-crossing
objects:
  item: [wolf, goat, cabbage]
  bank: [left, right]
init:
  - farmer-at(left)
  - at(wolf, left)
  - at(goat, left)
  - at(cabbage, left)
  - opposite(left, right)
  - opposite(right, left)
  - eats(wolf, goat)
  - eats(goat, cabbage)
goal:
  - at(wolf, right)
  - at(goat, right)
  - at(cabbage, right)
