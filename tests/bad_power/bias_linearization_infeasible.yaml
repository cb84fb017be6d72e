# expect: 11:38: error: the spec's own coils have no bias linearization (no W satisfies eq 27 to 1e-10 from 64 starts of eq 69-73; eq 27 has 12 constraints for 11 unknowns after removing the scaling freedom of zeta), so there is no bias column to take: give the bias as a list of currents, NSNS or NNSS
name: bad_linbias
title: 8-pole bearing with coils 4, 6, 7, 8 failed, which has no bias linearization (bias paper Example 2)
parameters: {g0: 1.0e-3, A: 4.91e-4, N: 200}
dofs: [x, y]
poles:
  - ring: {count: 8, first_angle: 0, gap: g0 - x*cos(theta) - y*sin(theta), area: A, turns: N}
iron: {saturation: 1.2, back_iron: {area: A}, journal: {area: A}}
coils:
  failed: [4, 6, 7, 8]
inverse: {kind: power_optimal, bias: {scheme: linearization, magnitude: 1}, force_max: 100}
