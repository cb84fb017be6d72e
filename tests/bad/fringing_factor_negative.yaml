# expect: 8:20: error: fringing factor -0.5 is outside 0 to 10 (the multiple of the textbook edge permeance; 1 is the textbook's)
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
fringing: {factor: -0.5, width: 0.02, length: 0.02}
