# expect: 9:11: error: pole 3 is in two coil sets
name: bad
dofs: [x, y]
poles:
  - ring: {count: 8, gap: 1.0e-3 - x*cos(theta) - y*sin(theta), area: 1.0e-4, turns: 100}
coils:
  sets:
    - [1, -2, 3]
    - [4, -3]
