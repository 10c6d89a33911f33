problem: c200
domain: counter
numbers: {top: 200}
init: [x = 0]
goal: x = 200
