# expect: 7:18: error: 'failed' names pole 12, but the spec has 8 poles
name: bad
dofs: [x, y]
poles:
  - ring: {count: 8, gap: 1.0e-3 - x*cos(theta) - y*sin(theta), area: 1.0e-4, turns: 100}
coils:
  failed: [6, 7, 12]
