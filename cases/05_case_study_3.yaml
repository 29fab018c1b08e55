# 05 — Case study 3 (paper Sect. 4.4, Prop. 5): {F_P', F_V, F_A, F_O} on the 6-DOF arm with
# an obstacle.
# Demonstrates a set that cannot be proved compatible: F_O (eq 22) and F_A conflict where
# the approach speed exceeds what one step of deceleration can absorb (eq 33). No
# reformulation is known, so an ASB is required; this case declares none, so the expected
# verdict is asb_required (compare 07, which adds ASB1).
ccert: 1
name: case_study_3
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
environment:
  obstacles:
    - name: block
      shape: box
      size: [0.3, 0.3, 0.3]
      pose: {xyz: [0.0, 0.8, 0.15]}
  envelopes: {joint: 0.1, cartesian: 0.1}
estate_constraints:
  - builtin: f_P
  - builtin: f_V
  - builtin: f_A
  - builtin: f_O
control_constraints:
  - builtin: "F_P'"
  - builtin: F_V
  - builtin: F_A
  - builtin: F_O
initial:
  q: [0, 0, 0, 0, 0, 0]
asb: none
