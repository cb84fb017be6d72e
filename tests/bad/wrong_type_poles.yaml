# expect: 5:3: error: expected a list for 'poles', got a map
name: bad
dofs: [x]
poles:
  gap: 1.0e-3 - x
  area: 1.0e-4
  turns: 100
