# expect: 19:15: error: the power-optimal table would have 360000 nodes (3600 angles x 100 magnitudes), more than the 100000 ambc tabulates: lower 'angles' or 'magnitudes'
# The issue's table: 3600 x 100 took 2 GB and wrote a 576 MB header.
name: table_3600x100
parameters: {g0: 1.0e-3, A: 4.91e-4, N: 200, Bsat: 1.2}
dofs: [x, y]
poles:
  - ring:
      count: 8
      first_angle: 0
      gap: g0 - x*cos(theta) - y*sin(theta)
      area: A
      turns: N
iron: {saturation: Bsat}
inverse:
  kind: power_optimal
  bias: {scheme: NSNS, magnitude: g0*Bsat/(4*mu0*N)}
  force_max: 400
  angles: 3600
  magnitudes: 100
