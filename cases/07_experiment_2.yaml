# 07 — Experiment 2 (paper Sect. 5.3, Fig. 11): safe behaviour with ASB1 (Algorithm 1)
# among the obstacles of the cutting-wheel mock-up. {F_P', F_V, F_A, F_O} with ±1.0 rad,
# ±1.5 rad/s (not reached), ±1.0 rad/s², e_j = 0.1 rad, e_c = 0.1 m, 500 Hz. ASB1 predicts
# its stop with 0.9 rad/s² (prediction_factor 0.9 of the 1.0 rad/s² limit).
# Demonstrates an incompatible set made safe by an ASB. The mock-up's CAD model is not
# published: a cylinder (the wheel) and a box (its frame) stand in for it.
ccert: 1
name: experiment_2
robot:
  urdf: robots/arm_6dof.urdf
control:
  level: velocity
  dt: 0.002          # 500 Hz [s]
  execution: exact
limits:
  position: {min: -1.0, max: 1.0}   # [rad]
  velocity: 1.5                     # ±1.5 rad/s
  acceleration: 1.0                 # ±1.0 rad/s²
environment:
  obstacles:
    - name: wheel
      shape: cylinder
      radius: 0.3
      length: 0.05
      pose: {xyz: [0.0, 0.75, 1.0], rpy: [0, 1.5707963267948966, 0]}   # axis along x
    - name: frame
      shape: box
      size: [0.6, 0.1, 0.3]
      pose: {xyz: [0.0, 0.75, 0.15]}
  envelopes: {joint: 0.1, cartesian: 0.1}   # e_j [rad], e_c [m]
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
asb:
  kind: max_deceleration
  prediction_factor: 0.9
# The motion of `ccert simulate` (issue 14): down onto the frame, sideways, up into the wheel,
# along it, each pressing on an obstacle so that ASB1 has to stop the arm at e_c.
task:
  point: {link: tool, xyz: [0, 0, 0]}
  segments:
    - {until: 1.0, velocity: [0, 0, -0.25]}    # down toward the frame [m/s]
    - {until: 3.0, velocity: [0.15, 0, 0]}     # sideways
    - {until: 4.5, velocity: [0, 0, 0.3]}      # up into the wheel
    - {until: 6.0, velocity: [0, 0.1, 0]}      # toward the wheel
