# expect: 9:15: error: iron has a non-positive saturation (-1.2 T)
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
iron:
  saturation: -1.2
