# expect: 11:10: error: undefined name 'g00' (did you mean 'g0'?)
name: bad
parameters:
  g0: 1.0e-3
dofs: [x]
pole_defaults:
  area: 1.0e-4
  turns: 100
poles:
  - gap: g0 - x
  - gap: g00 + x
