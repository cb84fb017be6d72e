# expect: 9:16: error: 'iron.path_length' is the path of finite-permeability iron: it needs iron.permeability
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
iron:
  path_length: 0.05
