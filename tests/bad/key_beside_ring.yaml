# expect: 9:5: error: 'label' must go inside 'ring'
name: bad
dofs: [x]
pole_defaults: {area: 1.0e-4, turns: 100}
poles:
  - gap: 1.0e-3 - x
  - gap: 1.0e-3 + x
  - ring: {count: 2, gap: 1.0e-3 + x}
    label: beside the ring
