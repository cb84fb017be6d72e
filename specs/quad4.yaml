# 4-pole radial bearing with an independent coil on every pole: power-optimal
# paper, section 6, eq 30 (the inductance example).
name: quad4
title: 4-pole radial bearing with independent coils (power paper, eq 30)
parameters:
  g0: 1.0e-3   # nominal air gap [m]
  a: 4.91e-4   # pole face area [m^2]
  N: 200       # turns per coil
dofs: [x, y]
poles:
  - ring:
      count: 4
      first_angle: 45*deg
      gap: g0 - x*cos(theta) - y*sin(theta)
      area: a
      turns: N
