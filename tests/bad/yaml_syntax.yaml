# expect: 4:6: error: YAML: end of sequence flow not found
name: bad
dofs: [x, y
poles:
  - {gap: 1.0e-3 - x, area: 1.0e-4, turns: 100}
