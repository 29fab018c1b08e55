# 06 — Experiment 1 (paper Sect. 5.2, Fig. 9–10): safe behaviour with compatible
# constraints. {F_P', F_V, F_A} with the paper's numbers: ±1.0 rad, ±1.5 rad/s,
# ±2.0 rad/s², e_j = 0.1 rad, 500 Hz. Only joints 2, 3 and 5 move (a planar fold-up in the
# (y, z) plane); the others are locked at 0.
# Demonstrates an active-joint subset with locked joints and an initial state near a
# limit (joint 5 starts close to its upper limit and is the first to decelerate).
ccert: 1
name: experiment_1
robot:
  urdf: robots/arm_6dof.urdf
  active_joints: [joint2, joint3, joint5]
  locked: {joint1: 0.0, joint4: 0.0, joint6: 0.0}
control:
  level: velocity
  dt: 0.002          # 500 Hz [s]
  execution: exact
limits:
  position: {min: -1.0, max: 1.0}   # [rad]
  velocity: 1.5                     # ±1.5 rad/s
  acceleration: 2.0                 # ±2 rad/s²
environment:
  envelopes: {joint: 0.1}           # e_j [rad]
estate_constraints:
  - builtin: f_P
  - builtin: f_V
  - builtin: f_A
control_constraints:
  - builtin: "F_P'"
  - builtin: F_V
  - builtin: F_A
initial:
  q: [0.0, 0.0, 0.6]                # extended arm; joint 5 near its limit [rad]
asb: none
# The motion of `ccert simulate` (issue 14): the tool point folds up faster than the arm can
# follow, into the joint limits, then comes back. The checks above do not read it.
task:
  point: {link: tool, xyz: [0, 0, 0]}
  segments:
    - {until: 2.5, velocity: [0, -1.0, 0.6]}   # brutal fold-up [m/s]
    - {until: 5.0, velocity: [0, 0.3, -0.2]}   # back toward the start, slower
