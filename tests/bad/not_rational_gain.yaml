# expect: 10:17: error: 'voltage_gain' is not a rational function of s
name: t
dofs: [z]
poles:
  - {area: 1e-3, turns: 100, gap: 1e-3 - z}
  - {area: 1e-3, turns: 100, gap: 1e-3 + z}
coils:
  resistance: 1
amplifier:
  voltage_gain: 1/(1 + sqrt(s))
  current_gain: 1
  sense_resistance: 1
operating_point:
  currents: [1, 1]
