# expect: 6:14: error: ring count must be a positive integer
name: bad
dofs: [x, y]
poles:
  - ring:
      count: 7/2
      gap: 1.0e-3 - x*cos(theta) - y*sin(theta)
      area: 1.0e-4
      turns: 100
