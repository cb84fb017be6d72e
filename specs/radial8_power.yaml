# The 8-pole bearing of the power paper's §5 with an independent coil on every
# leg, inverted power-optimally: i_o = 1/4·NSNS (eq 26), Q = I.
#
# Nondimensional current i = μ0 N I/(g0 B_sat) (eq 2), so i_o = 1/4 means
# I = g0·B_sat/(4 μ0 N) = 1.19 A here; nondimensional force f = F μ0/(a B_sat²),
# one unit = 562.7 N. Geometry as specs/radial8.yaml (bias paper Example 2).
name: radial8_power
title: 8-pole radial bearing, power-optimal inverse with 1/4 NSNS bias (power paper, section 5)
parameters:
  g0: 1.0e-3   # nominal air gap [m]
  A: 4.91e-4   # pole face area [m^2]
  N: 200       # turns per coil
  Bsat: 1.2    # saturation flux density [T]
dofs: [x, y]
poles:
  - ring:
      count: 8
      first_angle: 0
      gap: g0 - x*cos(theta) - y*sin(theta)
      area: A
      turns: N
iron:
  saturation: Bsat
  back_iron: {area: A}
  journal: {area: A}
coils:
  resistance: 0.5      # ohm per pole coil: for watts in the report
inverse:
  kind: power_optimal
  bias: {scheme: NSNS, magnitude: g0*Bsat/(4*mu0*N)}
  force_max: 400       # N: below the power-optimal map's saturation (412 N towards a pole)
  angles: 24
  magnitudes: 10
  flux_limited: true   # also |B| <= B_sat held past saturation, out to the capacity: a second table
