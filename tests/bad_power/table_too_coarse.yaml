# expect: 7:10: error: the interpolated table misses the requested force by 1.97% of force_max at force (x 165.521, y 364.147), more than the 0.1% it must meet: raise 'angles' or 'magnitudes', or lower 'force_max'
name: coarse
parameters: {g0: 1.0e-3, A: 4.91e-4, N: 200}
dofs: [x, y]
poles:
  - ring: {count: 8, first_angle: 0, gap: g0 - x*cos(theta) - y*sin(theta), area: A, turns: N}
inverse: {kind: power_optimal, bias: {scheme: NSNS, magnitude: 1.19}, force_max: 400, angles: 8, magnitudes: 3}
