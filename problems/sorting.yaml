# Three blocks on the table go into two bins; the magnet and the compass
# clash, so they must end up in different bins.
problem: three-blocks
domain: sorting
objects:
  block: [magnet, compass, brick]
  place: [table, bin-a, bin-b]
init:
  - in(magnet, table)
  - in(compass, table)
  - in(brick, table)
  - bin(bin-a)
  - bin(bin-b)
  - clash(magnet, compass)
  - clash(compass, magnet)
  - distance(table, bin-a) = 1
  - distance(table, bin-b) = 1
  - distance(bin-a, bin-b) = 2
  - distance(bin-b, bin-a) = 2
  - distance(bin-a, table) = 1
  - distance(bin-b, table) = 1
goal: "forall ?b - block: exists ?x - place: bin(?x) and in(?b, ?x)"
scene:
  arm:
    links:
      - {length: 1.0, width: 0.1}
      - {length: 1.0, width: 0.1}
    start: [0, 0]                          # stretched out over the table, between its slots
  locations:
    table: {slots: [[1.5, 0.6], [1.5, -0.6], [1.1, 1.2]]}
    bin-a: {slots: [[-0.45, 1.6], [0.25, 1.6]]}
    bin-b: {slots: [[-0.45, -1.6], [0.25, -1.6]]}
  objects:
    magnet: {size: [0.4, 0.4]}
    compass: {size: [0.4, 0.4]}
    brick: {size: [0.5, 0.3]}
  obstacles:
    post: {center: [-1.5, 0.0], size: [0.4, 0.4], angle: 0.4}   # in the way of the short route round the back
  planner: {name: rrt-connect, budget: {iterations: 5000, seconds: 2}, seed: 0}
