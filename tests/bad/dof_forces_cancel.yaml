# expect: 3:8: error: no current makes a force on dof 'x': the forces of poles 1 and 2 on it cancel (X_x = 0 at the nominal position, eq 16)
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
# One circuit straddling the rotor: its flux leaves one pole and returns
# through the opposite one, so the two pulls are always equal and opposite.
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
