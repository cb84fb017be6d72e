# expect: 14:47: error: bias scheme 'linearization' is not available yet (it needs the bias linearization solver): give the bias as a list of currents, NSNS or NNSS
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
inverse: {kind: power_optimal, bias: {scheme: linearization, magnitude: 1}, force_max: 10}
