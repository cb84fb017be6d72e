# expect: 7:30: error: pole 2 has non-positive turns (0)
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4}
poles:
  - {gap: 1.0e-3 - x, turns: 100}
  - {gap: 1.0e-3 + x, turns: 100 - 100}
