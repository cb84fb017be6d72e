# expect: 20:15: error: the power-optimal header would hold 2560000 table values (about 61.4 MB), more than the 32 MB a header may have: lower 'angles' or 'magnitudes'
# 40000 nodes of 4 vectors of 8 lanes, twice: a header of some 60 MB (issue 24:
# angles 3600, magnitudes 100 took 2 GB and wrote 576 MB).
name: table_header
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
  angles: 400
  magnitudes: 100
