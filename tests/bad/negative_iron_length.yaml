# expect: 9:26: error: back_iron has a non-positive length (-0.01 m)
name: bad
dofs: [x, y]
poles:
  - ring: {count: 4, gap: 1.0e-3 - x*cos(theta) - y*sin(theta), area: 1.0e-4, turns: 100}
iron:
  back_iron:
    area: 1.0e-4
    length: [0.01, 0.01, -0.01, 0.01]
