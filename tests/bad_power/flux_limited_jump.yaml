# expect: 26:3: error: towards (x 0.958419, y 0.285364) the flux-limited currents jump by 6.8% at |f| = 633.067: the minimum-power currents within B_sat end there as a branch of minima (a row released would leave B_sat at once) and go on on another, which a table interpolating in |f| cannot follow; this stator's flux-limited inverse cannot be tabulated yet (leave 'flux_limited' off)
# specs/radial12_alt_power.yaml with the flux-limited table asked for: its
# map jumps where a branch of minima ends (said before any table is built).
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
  flux_limited: true
  magnitudes: 16
