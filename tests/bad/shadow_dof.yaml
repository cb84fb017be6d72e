# expect: 4:3: error: parameter 'x' would shadow dof 'x'
name: bad
parameters:
  x: 1.0e-3
dofs: [x]
poles:
  - {gap: 1.0e-3 - x, area: 1.0e-4, turns: 100}
  - {gap: 1.0e-3 + x, area: 1.0e-4, turns: 100}
