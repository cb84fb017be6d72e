# expect: 9:15: error: coils has a non-positive resistance (-0.2 ohm)
name: bad_resistance
parameters: {g0: 1.0e-3}
dofs: [x]
poles:
  - {gap: g0 - x, area: 1.0e-4, turns: 100}
  - {gap: g0 + x, area: 1.0e-4, turns: 100}
coils:
  resistance: -0.2
