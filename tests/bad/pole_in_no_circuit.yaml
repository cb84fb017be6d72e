# expect: 10:11: error: pole 4 is in no circuit
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
  - gap: 1.0e-3 + x
circuits: [[1, 2], [3]]
