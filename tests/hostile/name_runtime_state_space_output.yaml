# expect: 3:7: error: 'state_space_output' is a name of the ambc runtime and cannot be the spec's name
# ambc::state_space_output is the runtime's; the old hand-kept list had lost it (issue 24).
name: state_space_output
parameters: {g0: 1.0e-3, A: 4.91e-4}
dofs: [x, y]
pole_defaults: {turns: 100}
poles:
  - {angle: 45*deg, area: A, gap: g0 - x*cos(theta) - y*sin(theta)}
  - {angle: 135*deg, area: A, gap: g0 - x*cos(theta) - y*sin(theta)}
  - {angle: 225*deg, area: A, gap: g0 - x*cos(theta) - y*sin(theta)}
  - {angle: 315*deg, area: A, gap: g0 - x*cos(theta) - y*sin(theta)}
