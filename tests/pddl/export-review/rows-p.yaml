problem: rows
domain: rows
init: [x = 0, y = 0, z = 0]
goal: x = 150 and y = 150 and z = 150
