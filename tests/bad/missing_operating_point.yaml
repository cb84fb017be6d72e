# expect: 9:1: error: an 'amplifier' needs an 'operating_point' with the bias current of every coil set
name: t
dofs: [z]
poles:
  - {area: 1e-3, turns: 100, gap: 1e-3 - z}
  - {area: 1e-3, turns: 100, gap: 1e-3 + z}
coils:
  resistance: 1
amplifier:
  voltage_gain: 2
  current_gain: 1
  sense_resistance: 1
