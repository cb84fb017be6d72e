# expect: 12:6: error: pole 3 is in two circuits
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
  - gap: 1.0e-3 + x
circuits:
  - [1, 2, 3]
  - [3, 4]
