# expect: 15:106: error: 'flux_limited_magnitudes' must be a whole number from 4 to 10000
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
iron: {saturation: 1.2}
inverse: {kind: power_optimal, bias: [1, 1], force_max: 10, flux_limited: true, flux_limited_magnitudes: 3}
