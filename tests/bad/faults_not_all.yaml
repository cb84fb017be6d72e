# expect: 11:9: error: expected 'all' or a list of failure sets for 'faults', got 'every'
name: bad
dofs: [x, y]
poles:
  - ring:
      count: 8
      gap: 1e-3 - x*cos(theta) - y*sin(theta)
      area: 1e-4
      turns: 100
iron: {saturation: 1.2}
faults: every
