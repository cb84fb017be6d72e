# expect: 6:6: error: unknown key 'gpa' in pole (did you mean 'gap'?)
name: bad
dofs: [x]
poles:
  - {gap: 1.0e-3 - x, area: 1.0e-4, turns: 100}
  - {gpa: 1.0e-3 + x, area: 1.0e-4, turns: 100}
