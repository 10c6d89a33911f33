# The classic instance: walkers of 1, 2, 5 and 10 minutes; the best is 17.
problem: bridge-1-2-5-10
domain: bridge-and-torch
objects:
  person: [ann, bob, cat, dan]
  side: [near, far]
init:
  - time(ann) = 1
  - time(bob) = 2
  - time(cat) = 5
  - time(dan) = 10
  - torch-at(near)
  - opposite(near, far)
  - opposite(far, near)
  - at(ann, near)
  - at(bob, near)
  - at(cat, near)
  - at(dan, near)
goal:
  - at(ann, far)
  - at(bob, far)
  - at(cat, far)
  - at(dan, far)
