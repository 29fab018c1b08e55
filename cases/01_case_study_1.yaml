# 01 — Case study 1 (paper Sect. 4.2): joint position, joint velocity and collision
# avoidance, {F_P, F_V, F_O}, on the 6-DOF arm with one obstacle.
# Demonstrates: the naive constraints are compatible together (Prop. 2: u = 0 is always
# admissible), so this case needs no ASB. Limits are those of experiment 1 (±1 rad,
# ±1.5 rad/s); F_O uses J_AB u <= d_AB / dt (eq 22) for every (body, obstacle) pair.
ccert: 1
name: case_study_1
robot:
  urdf: robots/arm_6dof.urdf
control:
  level: velocity
  dt: 0.002          # 500 Hz [s]
  execution: exact
limits:
  position: from_urdf   # ±1 rad in arm_6dof.urdf
  velocity: from_urdf   # 1.5 rad/s
  acceleration: 2.0     # ±2 rad/s² (part of the e-state; no F_A in this case)
environment:
  obstacles:
    - name: block
      shape: box
      size: [0.3, 0.3, 0.3]
      pose: {xyz: [0.0, 0.8, 0.15], rpy: [0, 0, 0]}
  envelopes: {joint: 0.1, cartesian: 0.1}
estate_constraints:
  - builtin: f_P
  - builtin: f_V
  - builtin: f_O
control_constraints:
  - builtin: F_P
  - builtin: F_V
  - builtin: F_O
initial:
  q: [0, 0, 0, 0, 0, 0]   # arm stretched along +y, at rest (qd, qdd default to 0)
asb: none
