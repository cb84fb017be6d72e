# expect: 6:13: error: undefined name 'x' (this value must be constant, and 'x' is a dof)
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - {angle: x, gap: 1.0e-3 - x}
  - {angle: pi, gap: 1.0e-3 + x}
