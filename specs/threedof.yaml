# Six-pole actuator controlling x, y and the torque about z: bias paper,
# Example 3 (Figure 6, eq 54). The paper leaves A, N, g0 and d open; the values
# below are this spec's choice. Every pole shares one stator (eq 55).
name: threedof
title: 3-dof force/torque actuator (bias paper, Example 3)
parameters:
  g0: 1.0e-3   # nominal air gap [m]
  A: 1.0e-4    # pole face area [m^2]
  N: 200       # turns per coil
  d: 25.0e-3   # moment arm of the gamma rotation at poles 2, 3, 5, 6 [m]
dofs:
  - x
  - y
  - {name: gamma, kind: rotation}
pole_defaults:
  area: A
  turns: N
poles:           # eq 54
  - gap: g0 - x
  - gap: g0 - y - d*gamma
  - gap: g0 - y + d*gamma
  - gap: g0 + x
  - gap: g0 + y - d*gamma
  - gap: g0 + y + d*gamma
iron:
  saturation: 1.2   # B_sat [T]: the paper gives none for Example 3; this spec's choice, as in Example 2
