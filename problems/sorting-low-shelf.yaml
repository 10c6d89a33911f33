# Backtracking: the shelf is the cheapest place for both blocks, but its
# ceiling is too low for the crate. tamp finds that the crate fits on no
# slot of the shelf in any orientation, hides every step that would put it
# there, and finds the next cheapest task plan: the crate goes to the crate bin.
problem: low-shelf
domain: sorting
objects:
  block: [brick, crate]
  place: [table, shelf, crate-bin]
init:
  - in(brick, table)
  - in(crate, table)
  - bin(shelf)
  - bin(crate-bin)
  - distance(table, shelf) = 1
  - distance(table, crate-bin) = 2
  - distance(shelf, crate-bin) = 2
  - distance(crate-bin, shelf) = 2
  - distance(shelf, table) = 1
  - distance(crate-bin, table) = 2
goal:
  - "exists ?x - place: bin(?x) and in(brick, ?x)"
  - "exists ?x - place: bin(?x) and in(crate, ?x)"
scene:
  arm:
    links:
      - {length: 1.0, width: 0.1}
      - {length: 1.0, width: 0.1}
    start: [0, 0]
  locations:
    table: {slots: [[1.5, 0.6], [1.5, -0.6]]}
    shelf: {slots: [[-0.35, 1.6], [0.35, 1.6]]}
    crate-bin: {slots: [[-1.6, -0.6], [-1.6, 0.6]]}
  objects:
    brick: {size: [0.3, 0.3]}
    crate: {size: [0.6, 0.6]}
  obstacles:
    ceiling: {center: [0, 2.1], size: [1.6, 0.5]}      # the shelf's underside is at y = 1.85
  planner: {name: rrt-connect, budget: {iterations: 5000, seconds: 2}, seed: 0}
