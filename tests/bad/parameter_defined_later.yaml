# expect: 4:8: error: undefined name 'a' (parameter 'a' is defined after this one)
name: bad
parameters:
  A: 2*a
  a: 1.0e-4
dofs: [x]
poles:
  - {gap: 1.0e-3 - x, area: A, turns: 100}
  - {gap: 1.0e-3 + x, area: A, turns: 100}
