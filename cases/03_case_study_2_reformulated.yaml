# 03 — Case study 2, reformulated (paper Sect. 4.3, Prop. 4): {F_P', F_V, F_A}.
# Demonstrates the fix of case 02: the braking-aware position limit F_P' (eq 26–29, eq 27
# with its sign slip corrected) keeps every joint able to stop before its limit, so the set
# is compatible; the reachable range shrinks by |qdd| dt² / 8 = 1e-6 rad at 500 Hz (eq 30).
ccert: 1
name: case_study_2_reformulated
robot:
  urdf: robots/arm_6dof.urdf
control:
  level: velocity
  dt: 0.002          # 500 Hz [s]
  execution: exact
limits:
  position: {min: -1.0, max: 1.0}   # [rad]
  velocity: 1.5                     # ±1.5 rad/s
  acceleration: 2.0                 # ±2 rad/s²
estate_constraints:
  - builtin: f_P
  - builtin: f_V
  - builtin: f_A
control_constraints:
  - builtin: "F_P'"
  - builtin: F_V
  - builtin: F_A
initial:
  q: [0, 0, 0, 0, 0, 0]
asb: none
