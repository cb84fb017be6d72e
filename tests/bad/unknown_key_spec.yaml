# expect: 3:1: error: unknown key 'tilte' in spec (did you mean 'title'?)
name: bad
tilte: misspelt title
dofs: [x]
poles:
  - {gap: 1.0e-3 - x, area: 1.0e-4, turns: 100}
  - {gap: 1.0e-3 + x, area: 1.0e-4, turns: 100}
