# expect: 7:1: error: an 'amplifier' needs the coil resistance ('coils: resistance')
name: t
dofs: [z]
poles:
  - {area: 1e-3, turns: 100, gap: 1e-3 - z}
  - {area: 1e-3, turns: 100, gap: 1e-3 + z}
amplifier:
  voltage_gain: 2
  current_gain: 1
  sense_resistance: 1
operating_point:
  currents: [1, 1]
