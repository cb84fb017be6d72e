# expect: 6:10: error: gap of pole 1 is undefined at the nominal position (division by zero)
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x + 1.0e-9/x
  - gap: 1.0e-3 + x
