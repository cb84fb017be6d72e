# expect: 13:12: error: every coil of the circuit of poles 3 and 4 has failed: no current can make flux in it
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
  - gap: 1.0e-3 + x
circuits: [[1, 2], [3, 4]]
coils:
  sets: [[1, -2], [3], [4]]
  failed: [4, 3]
