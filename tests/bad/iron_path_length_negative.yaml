# expect: 10:23: error: iron has a non-positive path_length for pole 2 (-0.06 m)
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
iron:
  permeability: 2000
  path_length: [0.05, -0.06]
