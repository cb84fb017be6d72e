# expect: 2:7: error: 'class' is a C++ keyword and cannot be a name
name: class
dofs: [x]
poles:
  - {gap: 1.0e-3 - x, area: 1.0e-4, turns: 100}
  - {gap: 1.0e-3 + x, area: 1.0e-4, turns: 100}
