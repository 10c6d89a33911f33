problem: c-goal300
domain: counter
numbers: {top: 10}
init: [x = 1]
goal: x = 300
