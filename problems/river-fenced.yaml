# Solvable symbolically, infeasible geometrically: a fence stands between the
# arm and the right bank. Every pose on the right bank puts the forearm through
# it, so no item can be put there; tamp says which step failed and why, exit 1.
problem: fenced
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
scene:
  arm:
    links:
      - {length: 1.0, width: 0.1}
      - {length: 1.0, width: 0.1}
    start: [-0.72, 1.45]
  locations:
    left:  {slots: [[1.9, 0.0], [1.6, 0.9], [1.6, -0.9]], rest: [1.5, 0.0]}
    right: {slots: [[-1.9, 0.0], [-1.6, 0.9], [-1.6, -0.9]], rest: [-1.5, 0.0]}
  objects:
    wolf: {size: [0.5, 0.5]}
    goat: {size: [0.5, 0.5]}
    cabbage: {size: [0.5, 0.5]}
  obstacles:
    fence: {center: [-1.25, 0.0], size: [0.1, 2.6]}
  planner: {name: rrt-connect, budget: {iterations: 5000, seconds: 2}, seed: 0}
