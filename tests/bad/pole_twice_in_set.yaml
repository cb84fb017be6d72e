# expect: 8:11: error: pole 1 is twice in one coil set
name: bad
dofs: [x, y]
poles:
  - ring: {count: 4, gap: 1.0e-3 - x*cos(theta) - y*sin(theta), area: 1.0e-4, turns: 100}
coils:
  sets:
    - [1, -1]
