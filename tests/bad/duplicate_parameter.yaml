# expect: 6:3: error: duplicate parameter 'A'
name: bad
parameters:
  A: 1.0e-4
  g0: 1.0e-3
  A: 2.0e-4
dofs: [x]
poles:
  - {gap: g0 - x, area: A, turns: 100}
  - {gap: g0 + x, area: A, turns: 100}
