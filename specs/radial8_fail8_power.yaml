# The 8-pole bearing of specs/radial8_power.yaml with coil 8 failed, inverted
# power-optimally. NSNS is no bias for it: with pole 8 dead, ¼·NSNS on the
# other seven makes a force at zero request (power paper eq 10 fails), so the
# inverse would be slew-rate limited. The bias column of the bearing's own
# fault-tolerant bias linearization (bias paper eq 28 at F = 0: c0·K·W_0 for
# the seven coils left) makes no force and gives H[i_o] full rank (eq 11) by
# construction: it is solved first and scaled so that its largest current is
# 1.19 A, the peak of ¼·NSNS in specs/radial8_power.yaml.
name: radial8_fail8_power
title: 8-pole radial bearing with coil 8 failed, power-optimal inverse biased along its bias linearization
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
  failed: [8]
  resistance: 0.5      # ohm per pole coil: for watts in the report
inverse:
  kind: power_optimal
  bias: {scheme: linearization, magnitude: g0*Bsat/(4*mu0*N)}
  # The map folds (singular KKT matrix) below 200 N in directions near -80 deg,
  # between pole 7 and the dead pole 8, and steepens before it: at 150 N the
  # table needs 48 directions to meet 0.1% of force_max (ambc checks it).
  force_max: 150       # N
  angles: 48
  magnitudes: 10
