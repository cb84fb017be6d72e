# expect: 6:29: error: area of pole 1 must not depend on the position
name: bad
dofs: [x]
pole_defaults: {turns: 100}
poles:
  - {gap: 1.0e-3 - x, area: 1.0e-4*(1 + x)}
  - {gap: 1.0e-3 + x, area: 1.0e-4}
