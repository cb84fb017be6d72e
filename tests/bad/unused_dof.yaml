# expect: 3:14: error: dof 'z' does not appear in any pole's gap
name: bad
dofs: [x, y, z]
poles:
  - ring: {count: 4, gap: 1.0e-3 - x*cos(theta) - y*sin(theta), area: 1.0e-4, turns: 100}
