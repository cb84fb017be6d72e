# expect: 8:5: error: pole 3 has no 'gap' (give it here or in pole_defaults)
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
  - label: no gap here
  - gap: 1.0e-3 + x
