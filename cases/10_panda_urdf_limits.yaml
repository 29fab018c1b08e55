# 10 — A real arm: the Franka Emika Panda (7 DOF) with its position and velocity limits
# read from its URDF (from_urdf), and per-joint acceleration limits from Franka's published
# "Limits for Panda" (a URDF has no acceleration field), at the FCI's 1 kHz.
# Demonstrates from_urdf, per-joint limits, and asymmetric position limits (joint 4 lies in
# [-3.0718, -0.0698] rad, so q = 0 is not admissible there).
ccert: 1
name: panda_urdf_limits
robot:
  urdf: robots/panda.urdf
control:
  level: velocity
  dt: 0.001          # 1 kHz [s]
  execution: exact
limits:
  position: from_urdf
  velocity: from_urdf
  acceleration:      # ±[rad/s²]
    panda_joint1: 15.0
    panda_joint2: 7.5
    panda_joint3: 10.0
    panda_joint4: 12.5
    panda_joint5: 15.0
    panda_joint6: 20.0
    panda_joint7: 20.0
estate_constraints:
  - builtin: f_P
  - builtin: f_V
  - builtin: f_A
control_constraints:
  - builtin: "F_P'"
  - builtin: F_V
  - builtin: F_A
initial:
  q: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]   # Franka's "ready" pose [rad]
asb: none
