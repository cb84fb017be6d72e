# expect: 3:8: error: 'title' contains '??', which starts a trigraph in C and C++ ('??/' is a backslash to a compiler with trigraphs): write '? ?'
name: bad_title
title: stable??/
parameters: {g0: 1.0e-3}
dofs: [x]
poles:
  - {gap: g0 - x, area: 1.0e-4, turns: 100}
  - {gap: g0 + x, area: 1.0e-4, turns: 100}
