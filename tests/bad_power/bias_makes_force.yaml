# expect: 14:38: error: the bias i_o produces a force 0.942478 along x at zero requested force (i_o'X i_o must be 0, power paper eq 10): this bias cannot avoid slew-rate limiting
name: bad_inverse
parameters: {g0: 1.0e-3, A: 1.0e-4, N: 100}
dofs: [x]
pole_defaults: {area: A, turns: N}
poles:
  - {gap: g0 - x}
  - {gap: g0 - x}
  - {gap: g0 + x}
  - {gap: g0 + x}
circuits: [[1, 2], [3, 4]]
coils:
  sets: [[1, -2], [3, -4]]
inverse: {kind: power_optimal, bias: [1, 0.5], force_max: 10}
