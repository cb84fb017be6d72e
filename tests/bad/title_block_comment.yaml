# expect: 3:8: error: 'title' contains '*/', which closes a block comment in C, C++, gmsh and GetDP
name: bad_title
title: a */ in a title
parameters: {g0: 1.0e-3}
dofs: [x]
poles:
  - {gap: g0 - x, area: 1.0e-4, turns: 100}
  - {gap: g0 + x, area: 1.0e-4, turns: 100}
