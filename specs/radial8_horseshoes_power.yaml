# An 8-pole heteropolar NSNS bearing wired as it is built: four horseshoes,
# each pair of poles in reverse series on one amplifier (pole 1 +I, pole 2 −I,
# …; docs/spec.md "Wiring an NSNS heteropolar bearing"), inverted
# power-optimally. Not from a paper: the power-optimal inverse over the
# currents of two-pole coils, so the variables (4 coil currents) are not the
# pole currents (8): each coil's two poles carry +I and −I. No combination of
# the four is flux-free, so K_coils is the identity and the coil table is the
# î table (one array). Each coil's two windings in series are 1 Ω, the same
# for all four, so Q = I is the copper loss. Geometry as specs/radial8.yaml,
# turned by half a pole pitch so that the pair 1-2 sits astride +x.
name: radial8_horseshoes_power
title: 8-pole NSNS bearing as four series horseshoes, power-optimal inverse
parameters:
  g0: 1.0e-3   # nominal air gap [m]
  A: 4.91e-4   # pole face area [m^2]
  N: 200       # turns per pole
  Bsat: 1.2    # saturation flux density [T]
dofs: [x, y]
poles:
  - ring:
      count: 8
      first_angle: 22.5*deg
      gap: g0 - x*cos(theta) - y*sin(theta)
      area: A
      turns: N
coils:
  sets: [[1, -2], [3, -4], [5, -6], [7, -8]]   # coil k: poles 2k−1 (+I) and 2k (−I), N then S
  resistance: 0.5      # ohm per pole winding: for watts in the report
iron:
  saturation: Bsat
  back_iron: {area: A}
  journal: {area: A}
inverse:
  kind: power_optimal
  bias: {scheme: NSNS, magnitude: g0*Bsat/(4*mu0*N)}
  force_max: 300
  angles: 48           # 24 misses the force by 0.42% of force_max: four coils turn the map faster with the angle than eight
  magnitudes: 10
  flux_limited: true
