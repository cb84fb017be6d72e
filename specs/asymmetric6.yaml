# Asymmetric 6-pole radial bearing: bias paper, Example 1 (Figure 3, Table 1).
name: asymmetric6
title: Asymmetric 6-pole radial bearing (bias paper, Example 1, Table 1)
parameters:
  g0: 1.0e-3   # nominal air gap [m]
  A: 1.0e-4    # 1 cm^2
  N: 200
dofs: [x, y]
pole_defaults:
  gap: g0 - x*cos(theta) - y*sin(theta)
poles:
  - {angle: 0*deg,   area: A,   turns: N}
  - {angle: 70*deg,  area: 2*A, turns: 2*N}
  - {angle: 125*deg, area: 2*A, turns: 3*N}
  - {angle: 160*deg, area: A,   turns: 2*N}
  - {angle: 240*deg, area: A,   turns: N}
  - {angle: 310*deg, area: 2*A, turns: 2*N}
iron:
  saturation: 1.2   # B_sat [T]: the paper gives none for Example 1; this spec's choice, as in Example 2
