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
# The report's scene: a 2-link arm between two banks, blocks of side 0.5, and
# two boxes above and below the base that make the arm fold to get across.
# Where each item starts follows from the init facts (at(wolf, left), ...).
scene:
  arm:
    base: [0, 0, 0]                     # x, y, theta of joint 0
    links:
      - {length: 1.0, width: 0.1}       # a continuous joint: angles wrap
      - {length: 1.0, width: 0.1}
    start: [-0.72, 1.45]                # joint angles (rad): the hand near (1.5, 0), left of the blocks
  locations:
    left:  {slots: [[1.9, 0.0], [1.6, 0.9], [1.6, -0.9]], rest: [1.5, 0.0]}
    right: {slots: [[-1.9, 0.0], [-1.6, 0.9], [-1.6, -0.9]], rest: [-1.5, 0.0]}
  objects:
    wolf: {size: [0.5, 0.5]}
    goat: {size: [0.5, 0.5]}
    cabbage: {size: [0.5, 0.5]}
  obstacles:
    top: {center: [0, 1.7], size: [1.2, 1.2]}
    bottom: {center: [0, -1.7], size: [1.2, 1.2]}
  planner: {name: rrt-connect, budget: {iterations: 5000, seconds: 2}, seed: 0}
