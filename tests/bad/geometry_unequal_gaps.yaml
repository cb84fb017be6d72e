# expect: 8:3: error: geometry has one bore round the rotor, but pole 2's nominal gap (0.0015 m) differs from pole 1's (0.001 m)
name: bad
dofs: [x]
poles:
  - {angle: 0, gap: 1.0e-3 - x, area: 4.0e-4, turns: 100}
  - {angle: pi, gap: 1.5e-3 + x, area: 4.0e-4, turns: 100}
geometry:
  rotor_radius: 40e-3
  pole_width: 20e-3
  slot_depth: 25e-3
  back_iron: 20e-3
  stack_length: 20e-3
