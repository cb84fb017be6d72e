# expect: 9:17: error: iron permeability 0.5 is below 1: it is the relative permeability mu_r of the iron (about 1000 to 10000 for electrical steel)
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
iron:
  permeability: 0.5
  path_length: 0.05
