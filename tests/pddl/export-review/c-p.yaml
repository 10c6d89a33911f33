problem: c10
domain: counter
numbers: {top: 10}
init: [x = 1]
goal: x = 10
