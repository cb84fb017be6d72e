# expect: 11:5: error: circuit of one pole: its flux has no return path
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
circuits:
  - [1, 2]
  - poles: [3]
