# expect: 12:15: error: geometry: pole_width of 1e-09 m is less than 1/50 of the cross-section's outer radius (0.086 m): a finite-element mesh fine enough for it all over the section would not end
# A cross-section no finite-element mesh resolves in bounded time: gmsh ran
# without end (slot_depth 1e9) or failed in a deleted folder (1e-9) (issue 24).
name: geometry_pole_width_tiny
parameters: {g0: 1.0e-3, A: 4.91e-4, N: 200, L: 24.55e-3}
dofs: [x, y]
poles:
  - ring: {count: 8, first_angle: 0, gap: g0 - x*cos(theta) - y*sin(theta), area: A, turns: N}
geometry:
  rotor_radius: 40e-3
  shaft_radius: 20e-3
  pole_width: 1e-9
  slot_depth: 25e-3
  back_iron: 20e-3
  stack_length: L
