# expect: 10:12: error: division by zero
name: bad
parameters:
  g0: 1.0e-3
  zero: 0
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: g0 - x
  - gap: g0/zero + x
