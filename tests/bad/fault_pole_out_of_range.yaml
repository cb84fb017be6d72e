# expect: 11:14: error: a failure set names pole 9, but the spec has 8 poles
name: bad
dofs: [x, y]
poles:
  - ring:
      count: 8
      gap: 1e-3 - x*cos(theta) - y*sin(theta)
      area: 1e-4
      turns: 100
iron: {saturation: 1.2}
faults: [[1, 9]]
