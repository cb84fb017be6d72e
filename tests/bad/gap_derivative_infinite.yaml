# expect: 6:10: error: gap of pole 1 has no finite derivative along 'x' at the nominal position: the force (eq 13) needs it
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x + 1.0e-5*sqrt(x)
  - gap: 1.0e-3 + x
