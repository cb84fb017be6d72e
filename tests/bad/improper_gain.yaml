# expect: 10:17: error: 'voltage_gain' is improper (numerator degree 1 above denominator degree 0): no amplifier has unbounded gain at high frequency
name: t
dofs: [z]
poles:
  - {area: 1e-3, turns: 100, gap: 1e-3 - z}
  - {area: 1e-3, turns: 100, gap: 1e-3 + z}
coils:
  resistance: 1
amplifier:
  voltage_gain: 2*s
  current_gain: 1
  sense_resistance: 1
operating_point:
  currents: [1, 1]
