# expect: 7:10: error: pole 2 has a non-positive gap at the nominal position (-0.001 m)
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: -1.0e-3 + x
