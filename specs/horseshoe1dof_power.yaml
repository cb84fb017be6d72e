# The power paper's one-dof example (§4, eq 18-25): two opposed horseshoes,
# one coil set each, bias i_o = c·{1, 1} (eq 20) with Q = I.
#
# For this spec F = k (i1² − i2²) with k > 0 from the model (X of the two sets);
# the unit tests scale it to eq 18 (i = √k·I) and check it against eq 22-23.
name: horseshoe1dof_power
title: One-dof opposed horseshoes, power-optimal inverse (power paper, section 4)
parameters:
  g0: 1.0e-3
  A: 1.0e-4
  N: 100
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
inverse:
  kind: power_optimal
  bias: {scheme: NSNS, magnitude: 1}   # A: c = 1 A in each horseshoe
  force_max: 50                        # N
  magnitudes: 33
