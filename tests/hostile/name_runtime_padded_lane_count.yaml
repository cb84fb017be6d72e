# expect: 3:7: error: 'padded_lane_count' is a name of the ambc runtime and cannot be the spec's name
# ambc::padded_lane_count is the runtime's; the old hand-kept list had lost it (issue 24).
name: padded_lane_count
parameters: {g0: 1.0e-3, A: 4.91e-4}
dofs: [x, y]
pole_defaults: {turns: 100}
poles:
  - {angle: 45*deg, area: A, gap: g0 - x*cos(theta) - y*sin(theta)}
  - {angle: 135*deg, area: A, gap: g0 - x*cos(theta) - y*sin(theta)}
  - {angle: 225*deg, area: A, gap: g0 - x*cos(theta) - y*sin(theta)}
  - {angle: 315*deg, area: A, gap: g0 - x*cos(theta) - y*sin(theta)}
