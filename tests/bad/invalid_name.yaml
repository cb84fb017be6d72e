# expect: 4:3: error: '1x' is not a valid name
name: bad
parameters:
  1x: 1.0e-3
dofs: [x]
poles:
  - {gap: 1.0e-3 - x, area: 1.0e-4, turns: 100}
  - {gap: 1.0e-3 + x, area: 1.0e-4, turns: 100}
