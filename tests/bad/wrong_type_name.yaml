# expect: 2:7: error: expected a string for 'name', got a list
name: [bad]
dofs: [x]
poles:
  - {gap: 1.0e-3 - x, area: 1.0e-4, turns: 100}
  - {gap: 1.0e-3 + x, area: 1.0e-4, turns: 100}
