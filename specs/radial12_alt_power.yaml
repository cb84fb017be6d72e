# The power-optimal inverse on a stator nobody published: the 12-pole bearing
# of specs/radial12_alt.yaml (alternating large and small poles, two turn
# counts), with the NSNS bias at a quarter of saturation. It checks the
# continuation, the fold and saturation searches on poles of two sizes and
# turns, against the direct minimisation and the round trips like the paper's
# radial8_power. No flux-limited table, a known gap: its trace lands on every
# node, but the flux-limited map of this stator jumps. Towards 48 deg the
# minimum with pole 3 and back iron 3-4 at B_sat ends near 573 N (released,
# the back iron would cross B_sat; held, its multiplier turns negative), and
# towards 11.6 deg the one with pole 1 ends at 571 N as back iron 12-1
# reaches B_sat; the currents jump by ~18% to another minimum there. A table
# interpolating in |f| cannot follow a jump (it would need a magnitude split
# there); asked for, the compiler says so (tests/bad_power/flux_limited_jump.yaml).
name: radial12_alt_power
title: 12-pole radial bearing of two pole sizes, power-optimal inverse with NSNS bias (not from a paper)
parameters:
  g0: 0.8e-3   # nominal air gap [m]
  A: 3.0e-4    # mean pole face area [m^2]
  N: 180       # mean turns per coil
  Bsat: 1.5    # saturation flux density [T]
dofs: [x, y]
poles:
  - ring:
      count: 12
      first_angle: 0
      gap: g0 - x*cos(theta) - y*sin(theta)
      area: A*(4 + cos(6*theta))/4
      turns: N*(3 + cos(6*theta))/3
iron:
  saturation: Bsat
  back_iron: {area: A}
  journal: {area: 1.2*A}
coils:
  resistance: 0.4      # ohm per pole coil: for watts in the report
inverse:
  kind: power_optimal
  bias: {scheme: NSNS, magnitude: g0*Bsat/(4*mu0*N)}
  force_max: 300
  angles: 48
  magnitudes: 16
