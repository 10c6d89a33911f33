problem: nb
domain: nb5
init: [x = 0]
goal: x = 5
