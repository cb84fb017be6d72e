# expect: 8:11: error: journal lists 3 areas, but the circuit has 4 segments
name: bad
dofs: [x, y]
poles:
  - ring: {count: 4, gap: 1.0e-3 - x*cos(theta) - y*sin(theta), area: 1.0e-4, turns: 100}
iron:
  journal:
    area: [1.0e-4, 1.0e-4, 1.0e-4]
