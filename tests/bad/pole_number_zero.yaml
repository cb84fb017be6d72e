# expect: 7:12: error: pole numbers start at 1, got 0
name: bad
dofs: [x, y]
poles:
  - ring: {count: 4, gap: 1.0e-3 - x*cos(theta) - y*sin(theta), area: 1.0e-4, turns: 100}
coils:
  failed: [0]
