# expect: 14:13: error: 'currents' needs 2 entries (one bias current per coil set), got 3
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
operating_point:
  currents: [1, 1, 1]
