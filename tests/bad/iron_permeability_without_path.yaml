# expect: 9:17: error: iron.permeability needs iron.path_length: the length of iron in series with each pole's gap (its leg and its share of back iron and journal) [m]
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
iron:
  permeability: 2000
