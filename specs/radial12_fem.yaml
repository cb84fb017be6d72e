# A 12-pole radial bearing (not from a paper) with a cross-section for
# `ambc fem`, to see whether the fringing fitted on radial8_fem carries over to
# a stator of other proportions: a smaller gap against a narrower tooth
# (g0/w = 0.6/14 against radial8_fem's 1/20), a longer stack and twelve slots.
#   rotor (journal) radius 50 mm on a 30 mm non-magnetic shaft;
#   teeth 14 mm wide over a 30 mm stack: A = 4.2e-4 m^2;
#   slots 30 mm deep; back iron 16 mm; 150 turns per pole.
# No failure cases; the FE model's iron is the default mu_r 10000.
# Measured (`ambc fem specs/radial12_fem.yaml`): the fit finds k = 0.718,
# within 4 % of radial8_fem's 0.689, and brings the circuit from 1.5 % to
# 0.18 % rms of FE (docs/spec.md, `geometry`).
name: radial12_fem
title: 12-pole radial bearing with a cross-section for the finite-element check
parameters:
  g0: 0.6e-3   # nominal air gap [m]
  L: 30e-3     # stack length [m]
  w: 14e-3     # tooth width [m]
  N: 150       # turns per coil
dofs: [x, y]
poles:
  - ring:
      count: 12
      first_angle: 15*deg
      gap: g0 - x*cos(theta) - y*sin(theta)
      area: w*L
      turns: N
iron:
  saturation: 1.2
  back_iron: {area: 16e-3*L}
  journal: {area: 20e-3*L}
geometry:
  rotor_radius: 50e-3
  shaft_radius: 30e-3
  pole_width: w
  slot_depth: 30e-3
  back_iron: 16e-3
  stack_length: L
