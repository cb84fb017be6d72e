# expect: 9:38: error: H[i_o] has rank below 2 (power paper eq 11): some force direction cannot be changed at f = 0 with finite di/dt, so this bias cannot avoid slew-rate limiting
name: bad_rank
parameters: {g0: 1.0e-3, A: 4.91e-4, N: 200}
dofs: [x, y]
poles:
  - ring: {count: 8, first_angle: 0, gap: g0 - x*cos(theta) - y*sin(theta), area: A, turns: N}
coils: {null_space: keep}
# The flux-free pattern {1, ..., 1}: no force at zero, and no way to change it (eq 11).
inverse: {kind: power_optimal, bias: [1, 1, 1, 1, 1, 1, 1, 1], force_max: 10}
