# expect: 3:8: error: 'title' is not valid UTF-8
name: bad_title
title: Exaêple
parameters: {g0: 1.0e-3}
dofs: [x]
poles:
  - {gap: g0 - x, area: 1.0e-4, turns: 100}
  - {gap: g0 + x, area: 1.0e-4, turns: 100}
