# expect: 7:1: error: 'plant' needs an 'amplifier': it belongs to the electrical model
name: t
dofs: [z]
poles:
  - {area: 1e-3, turns: 100, gap: 1e-3 - z}
  - {area: 1e-3, turns: 100, gap: 1e-3 + z}
plant:
  inertia: [3]
