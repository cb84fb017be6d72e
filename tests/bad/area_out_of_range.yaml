# expect: 6:5: error: pole 1 has an area outside the range of double precision
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - {gap: 1.0e-3 - x, area: 10^400}
  - gap: 1.0e-3 + x
