# expect: 3:11: error: dof 'y' changes no gap at the nominal position (every derivative of a gap along it is 0 there): no current can make a force on it
name: bad
dofs: [x, y]
pole_defaults: {area: 1.0e-4, turns: 100}
# y enters the gaps only squared: at y = 0 it moves none of them.
poles:
  - gap: 1.0e-3 - x + y^2
  - gap: 1.0e-3 - x + y^2
  - gap: 1.0e-3 + x + y^2
  - gap: 1.0e-3 + x + y^2
circuits: [[1, 2], [3, 4]]
coils:
  sets: [[1, -2], [3, -4]]
