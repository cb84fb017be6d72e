# expect: 2:1: error: missing required key 'name'
title: a spec without a name
dofs: [x]
poles:
  - {gap: 1.0e-3 - x, area: 1.0e-4, turns: 100}
  - {gap: 1.0e-3 + x, area: 1.0e-4, turns: 100}
