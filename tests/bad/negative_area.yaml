# expect: 9:29: error: pole 2 has a non-positive area (-0.0001 m^2)
name: bad
parameters:
  A: 1.0e-4
dofs: [x]
pole_defaults: {turns: 100}
poles:
  - {gap: 1.0e-3 - x, area: A}
  - {gap: 1.0e-3 + x, area: A - 2*A}
