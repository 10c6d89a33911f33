# The report's 'more links': the river crossing with a 3-link arm whose elbow
# and wrist are bounded joints (the shoulder turns freely).
problem: three-links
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
      - {length: 0.9, width: 0.1}                       # shoulder: continuous
      - {length: 0.7, width: 0.1, limits: [-2.6, 2.6]}  # elbow: bounded
      - {length: 0.5, width: 0.1, limits: [-2.0, 2.0]}  # wrist: bounded
    start: [-1.1, 1.83, 0.0]                          # the hand at (1.3, 0), left of the blocks
  locations:
    left:  {slots: [[1.9, 0.0], [1.6, 0.9], [1.6, -0.9]], rest: [1.4, 0.0]}
    right: {slots: [[-1.9, 0.0], [-1.6, 0.9], [-1.6, -0.9]], rest: [-1.4, 0.0]}
  objects:
    wolf: {size: [0.5, 0.5]}
    goat: {size: [0.5, 0.5]}
    cabbage: {size: [0.5, 0.5]}
  obstacles:
    top: {center: [0, 1.7], size: [1.2, 1.2]}
    bottom: {center: [0, -1.7], size: [1.2, 1.2]}
  planner: {name: rrt-connect, budget: {iterations: 5000, seconds: 2}, seed: 0}
