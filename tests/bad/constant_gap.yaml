# expect: 6:10: error: gap of pole 1 depends on no dof: it can produce no force
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3
  - gap: 1.0e-3 + x
