# expect: 3:11: error: the force on dof 'y' is a fixed multiple of the force on 'x' for every current (X_y = 1 X_x at the nominal position, eq 16): the actuator cannot push it independently
name: bad
dofs: [x, y]
pole_defaults: {area: 1.0e-4, turns: 100}
# Every gap moves with x + y: the two dofs cannot be told apart.
poles:
  - gap: 1.0e-3 - x - y
  - gap: 1.0e-3 - x - y
  - gap: 1.0e-3 + x + y
  - gap: 1.0e-3 + x + y
circuits: [[1, 2], [3, 4]]
coils:
  sets: [[1, -2], [3, -4]]
