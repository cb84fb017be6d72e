# expect: 5:25: error: expected 'translation' or 'rotation' for 'kind', got 'rotaton'
name: bad
dofs:
  - x
  - {name: gamma, kind: rotaton}
poles:
  - {gap: 1.0e-3 - x - 0.01*gamma, area: 1.0e-4, turns: 100}
  - {gap: 1.0e-3 + x + 0.01*gamma, area: 1.0e-4, turns: 100}
