# 8-pole symmetric radial bearing with an independent coil on every pole.
# Maslen & Meeker (1995), "Fault tolerance of magnetic bearings by generalized
# bias current linearization", Example 2 (Figure 4).
name: radial8
title: 8-pole symmetric radial bearing, all coils alive (bias paper, Example 2)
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
iron:
  saturation: 1.2      # B_sat [T]
  back_iron: {area: A} # "the flux path areas in the back iron and in the journal
  journal: {area: A}   #  are the same as the pole face area"
faults: [[8], [7, 8], [6, 7, 8]]   # failure cases solved in advance (bias paper §5.1)
