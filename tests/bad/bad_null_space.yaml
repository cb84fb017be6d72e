# expect: 7:15: error: expected 'remove' or 'keep' for 'null_space', got 'drop'
name: bad
dofs: [x, y]
poles:
  - ring: {count: 4, gap: 1.0e-3 - x*cos(theta) - y*sin(theta), area: 1.0e-4, turns: 100}
coils:
  null_space: drop
