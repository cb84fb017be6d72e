# expect: 5:12: error: duplicate dof 'x'
name: bad
dofs:
  - x
  - {name: x, kind: rotation}
poles:
  - {gap: 1.0e-3 - x, area: 1.0e-4, turns: 100}
  - {gap: 1.0e-3 + x, area: 1.0e-4, turns: 100}
