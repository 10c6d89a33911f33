problem: ip
domain: stairs
init: [on(0), broken(2), broken(3)]
goal: on(6)
