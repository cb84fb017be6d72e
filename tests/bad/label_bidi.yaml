# expect: 6:27: error: 'label' contains the bidirectional formatting character U+202E, which makes a comment of the generated code read differently from what a compiler sees
name: bad_label
parameters: {g0: 1.0e-3}
dofs: [x]
poles:
  - {gap: g0 - x, label: "upper \u202E rewol", area: 1.0e-4, turns: 100}
  - {gap: g0 + x, area: 1.0e-4, turns: 100}
