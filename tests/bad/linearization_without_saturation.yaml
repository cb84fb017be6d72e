# expect: 10:16: error: the bias linearization needs iron.saturation: its bias and load capacity are chosen against B_sat
name: bad
dofs: [x, y]
poles:
  - ring:
      count: 8
      gap: 1e-3 - x*cos(theta) - y*sin(theta)
      area: 1e-4
      turns: 100
linearization: {starts: 8}
