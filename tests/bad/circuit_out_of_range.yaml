# expect: 10:24: error: circuit names pole 5, but the spec has 4 poles
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
  - gap: 1.0e-3 + x
circuits: [[1, 2], [3, 5]]
