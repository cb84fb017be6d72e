# expect: 8:3: error: unknown key 'colour' in iron
name: bad
dofs: [x]
poles:
  - {gap: 1.0e-3 - x, area: 1.0e-4, turns: 100}
  - {gap: 1.0e-3 + x, area: 1.0e-4, turns: 100}
iron:
  colour: grey
