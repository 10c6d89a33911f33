problem: du
domain: dbl
objects: {ctr: [a, b]}
init: [v(a) = 3, v(b) = 0]
goal: v(b) = 3
