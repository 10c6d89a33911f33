problem: c256
domain: counter
numbers: {top: 256}
init: [x = 0]
goal: x = 256
