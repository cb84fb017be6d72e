# expect: 10:16: error: 'path_length' needs 2 entries (one per pole), got 3
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
iron:
  permeability: 2000
  path_length: [0.05, 0.06, 0.07]
