# expect: 7:21: error: unbalanced parenthesis: ')' has no matching '('
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: '1.0e-3 + x)'
