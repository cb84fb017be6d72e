# expect: 8:59: error: fringing has a non-positive reach (0 m)
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
fringing: {factor: 0.5, width: 0.02, length: 0.02, reach: 0}
