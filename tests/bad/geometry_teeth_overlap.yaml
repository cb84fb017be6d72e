# expect: 11:15: error: geometry: teeth of pole_width 0.04 m overlap at the bore (radius 0.041 m): poles 1 and 2 are 45 deg apart, a tooth spans 58.39 deg
name: bad
parameters: {g0: 1.0e-3}
dofs: [x, y]
poles:
  - ring: {count: 8, first_angle: 0, gap: g0 - x*cos(theta) - y*sin(theta), area: 8.0e-4, turns: 100}
geometry:
  rotor_radius: 40e-3
  slot_depth: 25e-3
  back_iron: 20e-3
  pole_width: 40e-3
  stack_length: 20e-3
