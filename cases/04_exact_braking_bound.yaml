# 04 — The exact discrete braking bound {F_P*, F_V, F_A} (beyond the paper, DESIGN.md §2;
# cf. Faroni et al. 2018): u <= min over integers m >= 0 of
# (d + |qdd_m| dt² m(m+1)/2) / ((m+1) dt), d = q_M - q.
# Demonstrates the least conservative compatible position limit: tight along the fastest
# approach (the admissible interval shrinks to one point), so a double-precision controller
# can find C_A empty by rounding. Reference values (unit tests; this case runs at
# 500 Hz) at dt = 0.01, |qdd| = 2:
# d = 0.5625 -> 1.49, d = 0.1 -> 0.6225, d = 0.0149 -> 0.234166667.
ccert: 1
name: exact_braking_bound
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
  - builtin: F_P*
  - builtin: F_V
  - builtin: F_A
initial:
  q: [0, 0, 0, 0, 0, 0]
asb: none
