problem: nb
domain: nb
init: [x = 0]
goal: x = 5
