# expect: 12:21: error: a list of back_iron areas needs a single circuit; with several, give each circuit its own back_iron
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
  - gap: 1.0e-3 + x
circuits: [[1, 2], [3, 4]]
iron:
  back_iron: {area: [1.0e-4]}
