# expect: 8:11: error: unknown key 'permance' in leakage (did you mean 'permeance'?)
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
leakage: {permance: 1e-8}
