# 08 — Experiment 3 (paper Sect. 5.4, Fig. 12–13): mixable ASB (ASB1 + ASB2, Algorithm 2)
# with the Faverjon–Tournassoud damper F_C (eq 35–36) above an infinite horizontal plane.
# {F_P', F_V, F_A, F_O, F_C} with ±1.0 rad, ±1.5 rad/s, ±1.0 rad/s², d_i = 0.15 m,
# d_s = 0.07 m, e_c = 0.05 m, e_j = 0.1 rad, 500 Hz; joints 2, 3 and 5 only, as in
# experiment 1.
# Not given by the paper (chosen here): alpha = 0.9 ("alpha ≲ 1"), a = 0.1 m/s, and the
# plane's height. The base and body1 stand on a column through the plane: no active joint
# moves them, so they form no (link, obstacle) pair.
ccert: 1
name: experiment_3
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
  acceleration: 1.0                 # ±1.0 rad/s²
environment:
  obstacles:
    - name: table
      shape: half_space             # solid where normal · x <= offset
      normal: [0, 0, 1]
      offset: 0.25                  # the plane z = 0.25 m
  envelopes: {joint: 0.1, cartesian: 0.05}   # e_j [rad], e_c [m]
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
  - builtin: F_C                    # parameters from asb.damper
initial:
  q: [0, 0, 0]
asb:
  kind: mixable
  prediction_factor: 1.0
  alpha: 0.9
  damper: {a: 0.1, d_s: 0.07, d_i: 0.15}   # [m/s], [m], [m]
# The motion of `ccert simulate` (issue 14): to a setpoint above the plane, then pressed onto
# it while asked to slide along it, then away.
task:
  point: {link: tool, xyz: [0, 0, 0]}
  segments:
    - {until: 2.5, target: [0, 0.6, 0.45], gain: 1.0, max_speed: 0.1}  # fold in, high [m]
    - {until: 5.0, velocity: [0, 0, -0.05]}                           # down onto the plane [m/s]
    - {until: 9.0, velocity: [0, 0.05, -0.01]}                        # slide out, pressing
    - {until: 10.0, velocity: [0, 0, 0.1]}                            # away from it
