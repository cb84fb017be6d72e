# expect: 6:29: error: expected a number or expression for 'area', got a list
name: bad
dofs: [x]
pole_defaults: {turns: 100}
poles:
  - {gap: 1.0e-3 - x, area: [1.0e-4, 2.0e-4]}
  - {gap: 1.0e-3 + x, area: 1.0e-4}
