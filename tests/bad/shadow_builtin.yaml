# expect: 4:3: error: parameter 'pi' would shadow the built-in 'pi'
name: bad
parameters:
  pi: 3.14159
dofs: [x]
poles:
  - {gap: 1.0e-3 - x, area: 1.0e-4, turns: 100}
  - {gap: 1.0e-3 + x, area: 1.0e-4, turns: 100}
