# expect: 8:11: error: missing required key 'width' in fringing
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
fringing: {factor: 0.5, length: 0.02}
