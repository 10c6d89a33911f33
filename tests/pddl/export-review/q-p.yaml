problem: q
domain: two-counters
objects: {ctr: [a, b]}
init: [v(a) = 0, v(b) = 1]
goal: v(a) = 4 and v(b) = 3
