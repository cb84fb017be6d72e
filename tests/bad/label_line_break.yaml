# expect: 6:27: error: 'label' must be one line without control characters
name: bad_label
parameters: {g0: 1.0e-3}
dofs: [x]
poles:
  - {gap: g0 - x, label: "upper\n#include <evil>", area: 1.0e-4, turns: 100}
  - {gap: g0 + x, area: 1.0e-4, turns: 100}
