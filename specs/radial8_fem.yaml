# radial8 (bias paper, Example 2) with a cross-section for `ambc fem`, the
# finite-element check of the circuit model. Circuit numbers as radial8:
# g0 = 1 mm, A = 4.91e-4 m^2, N = 200, 8 poles, B_sat = 1.2 T; no failure
# cases. A plausible geometry for them (an assumption, not from the paper):
#   rotor (journal) radius 40 mm on a 20 mm non-magnetic shaft, so the
#   journal ring (20 mm x 24.55 mm) has the pole area A;
#   teeth 20 mm wide over a 24.55 mm stack: 20 mm * 24.55 mm = A;
#   slots 25 mm deep; back iron 20 mm thick, again the area A.
name: radial8_fem
title: 8-pole radial bearing of radial8 with a cross-section for the finite-element check
parameters:
  g0: 1.0e-3   # nominal air gap [m]
  A: 4.91e-4   # pole face area [m^2]
  N: 200       # turns per coil
  L: 24.55e-3  # stack length [m]
dofs: [x, y]
poles:
  - ring:
      count: 8
      first_angle: 0
      gap: g0 - x*cos(theta) - y*sin(theta)
      area: A
      turns: N
iron:
  saturation: 1.2
  back_iron: {area: A}
  journal: {area: A}
geometry:
  rotor_radius: 40e-3
  shaft_radius: 20e-3
  pole_width: A/L      # 20 mm
  slot_depth: 25e-3
  back_iron: 20e-3
  stack_length: L
