# expect: 5:53: error: unknown function 'sinn' (did you mean 'sin'?)
name: bad
dofs: [x, y]
poles:
  - ring: {count: 4, gap: 1.0e-3 - x*cos(theta) - y*sinn(theta), area: 1.0e-4, turns: 100}
