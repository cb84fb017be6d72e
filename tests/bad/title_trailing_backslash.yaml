# expect: 3:9: error: 'title' ends in a backslash, which would continue a C or C++ comment of the generated header onto its next line
name: bad_title
title: "a title that ends in a backslash \\"
parameters: {g0: 1.0e-3}
dofs: [x]
poles:
  - {gap: g0 - x, area: 1.0e-4, turns: 100}
  - {gap: g0 + x, area: 1.0e-4, turns: 100}
