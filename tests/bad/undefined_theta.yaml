# expect: 11:22: error: undefined name 'theta' (this pole has no angle)
name: bad
parameters:
  g0: 1.0e-3
dofs: [x, y]
pole_defaults:
  area: 1.0e-4
  turns: 100
poles:
  - {angle: 0, gap: g0 - x*cos(theta) - y*sin(theta)}
  - {gap: g0 - x*cos(theta) - y*sin(theta)}
