# 12 — The planar arm and wall of case 11 with a velocity limit below what one step of
# deceleration absorbs (q̇_M = 0.04 rad/s < |q̈| δt = 0.05 rad/s): every joint can stop in one
# step, so u = 0 is admissible on every e-state within the limits and the naive set
# {F_P, F_V, F_A, F_O} is compatible (DESIGN.md §2; Prop. 2 with F_A). Expected: certified
# by the witness control u = 0, no false finding, with the validity caveat (F_O keeps the
# distance non-negative only to first order).
ccert: 1
name: planar_wall_slow
robot:
  urdf: robots/planar_3dof.urdf
control:
  level: velocity
  dt: 0.01           # 100 Hz [s]
  execution: exact
limits:
  position: {min: -1.5, max: 1.5}   # [rad]
  velocity: 0.04                    # ±0.04 rad/s
  acceleration: 5.0                 # ±5 rad/s²: |q̈| δt = 0.05 rad/s
environment:
  obstacles:
    - name: wall
      shape: box
      size: [0.2, 3.0, 0.5]
      pose: {xyz: [1.1, 0.0, 0.0]}
estate_constraints:
  - builtin: f_P
  - builtin: f_V
  - builtin: f_A
  - builtin: f_O
control_constraints:
  - builtin: F_P
  - builtin: F_V
  - builtin: F_A
  - builtin: F_O
initial:
  q: [1.2, -0.6, -0.6]
asb: none
