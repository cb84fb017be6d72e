# expect: 8:22: error: leakage has a negative permeance (-1e-08 H)
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
leakage: {permeance: -1e-8}
