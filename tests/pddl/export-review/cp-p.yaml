problem: cp
domain: computed
init: [x = 0]
goal: mark(3)
