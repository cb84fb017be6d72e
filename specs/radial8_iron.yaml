# The 8-pole bearing of specs/radial8.yaml with what the papers' ideal circuit
# leaves out (issue 16): iron of finite permeability, fringing at the pole
# faces and slot leakage between neighbouring poles. Not from a paper. The
# stator is like radial8_fem's (rotor radius 40 mm, pole face 20 mm x
# 24.55 mm = A, legs 25 mm) with a thinner back iron, 12 mm:
# - each pole's iron path at the pole's area: its 25 mm leg, plus half of the
#   back-iron arc (28 mm at 12 mm x 24.55 mm) and half of the journal arc
#   (13.5 mm, same section), scaled to the pole's area: 25 + 41.5*4.91/2.95
#   = 94 mm; mu_r 2000 (linear, well below saturation) makes it 4.7 % of the gap;
# - fringing: 0.69 times the textbook edge permeance, reaching 6.1 mm (half
#   the 12.2 mm slot opening at the bore): what `ambc fem` fits on
#   radial8_fem's finite-element model, whose teeth and slots are these;
# - slot leakage mu0 * stack * slot depth / (3 * slot width) = 2e-8 H between
#   neighbouring poles (the 1/3: the coil's mmf grows along the slot).
# An amplifier and bias currents make the dynamics (inductance with leakage,
# K_i, K_x with iron and fringing) part of the example.
name: radial8_iron
title: 8-pole radial bearing with iron permeability, fringing and slot leakage
parameters:
  g0: 1.0e-3   # nominal air gap [m]
  A: 4.91e-4   # pole face area [m^2]
  N: 200       # turns per coil
dofs: [x, y]
poles:
  - ring:
      count: 8
      first_angle: 0   # pole 1 on the +x axis, then counter-clockwise
      gap: g0 - x*cos(theta) - y*sin(theta)
      area: A
      turns: N
coils:
  resistance: 0.8      # ohm per pole coil
iron:
  saturation: 1.2      # B_sat [T]
  back_iron: {area: A}
  journal: {area: A}
  permeability: 2000   # relative permeability of stator and rotor iron
  path_length: 94e-3   # iron in series with each pole's gap, at the pole's area [m]
fringing: {factor: 0.69, width: 20e-3, length: 24.55e-3, reach: 6.1e-3}
leakage: {permeance: 2e-8}   # [H] between each two neighbouring poles
faults: [[8]]
amplifier:
  voltage_gain: 20
  current_gain: 20
  sense_resistance: 0.5
  bus_voltage: 150
operating_point:
  currents: [2.5, -2.5, -2.5, 2.5, 2.5, -2.5, -2.5, 2.5]   # bias in N S S N N S S N order [A]
