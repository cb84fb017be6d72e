# Two opposed horseshoe magnets acting on a mass along x: power-optimal paper,
# section 4 (Figure 2, eq 18). Each horseshoe is its own magnetic circuit and
# carries one coil current through both of its poles (reverse series, so the
# two pole coils drive flux round the horseshoe the same way).
name: horseshoe1dof
title: One-dof actuator of two opposed horseshoes (power paper, eq 18)
parameters:
  g0: 1.0e-3   # nominal air gap [m]
  A: 1.0e-4    # pole face area [m^2]
  N: 100       # turns per pole coil
dofs: [x]
pole_defaults:
  area: A
  turns: N
poles:
  - {label: upper horseshoe a, gap: g0 - x}
  - {label: upper horseshoe b, gap: g0 - x}
  - {label: lower horseshoe a, gap: g0 + x}
  - {label: lower horseshoe b, gap: g0 + x}
circuits: [[1, 2], [3, 4]]
coils:
  sets:
    - [1, -2]
    - [3, -4]
