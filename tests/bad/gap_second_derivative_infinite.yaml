# expect: 7:10: error: gap of pole 2 has no finite second derivative along 'x' at the nominal position: the stiffness needs it
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x + x^(3/2)
