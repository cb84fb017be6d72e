# expect: 8:3: error: geometry needs every pole's angle on the stator ring; pole 2 (line 6) has none
name: bad
dofs: [x]
poles:
  - {angle: 0, gap: 1.0e-3 - x, area: 4.0e-4, turns: 100}
  - {gap: 1.0e-3 + x, area: 4.0e-4, turns: 100}
geometry:
  rotor_radius: 40e-3
  pole_width: 20e-3
  slot_depth: 25e-3
  back_iron: 20e-3
  stack_length: 20e-3
