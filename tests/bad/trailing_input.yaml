# expect: 6:20: error: unexpected 'x' after a complete expression
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - 2x
  - gap: 1.0e-3 + x
