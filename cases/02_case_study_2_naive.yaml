# 02 — Case study 2, naive formulation (paper Sect. 4.3): joint position, velocity and
# acceleration limits, {F_P, F_V, F_A}, on the 6-DOF arm.
# Demonstrates an incompatible set: F_P (eq 18–19) lets a joint reach its limit at full
# speed, where F_A (eq 23–24) cannot brake in one step. Witness (DESIGN.md §2, a unit test
# at dt = 0.01; this case runs at 500 Hz): q = 0.99, q_M = 1, qd = 1.5, |qdd| = 2 gives
# u <= 1.0 (F_P) and u >= 1.48 (F_A).
# Without the methodology the overshoot reaches 0.5625 rad (the paper's "0.56 rad").
ccert: 1
name: case_study_2_naive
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
  - builtin: F_P
  - builtin: F_V
  - builtin: F_A
initial:
  q: [0, 0, 0, 0, 0, 0]
asb: none
