# 13 — Experiment 1's fold-up (case 06) on a drive that ramps its velocity over the period
# (`execution: linear_ramp`) with a joint envelope of 1 µrad. The braking bound F_P' keeps
# q + u δt below the limit, but the ramp from q̇ to u gets there later and goes further: a
# joint braking at |q̈| from q̇ = |q̈| δt at the limit passes it by |q̈| δt²/2 = 4e-6 rad
# within one period, four times the envelope.
# Demonstrates the validity analysis (Def. 2): verdict `invalid` (exit 1) with the envelope
# that is proved to suffice. With `envelopes: {joint: 1e-5}` it is `inconclusive`: the limits
# are kept within the envelope, but the samples beyond them are states the compatibility
# analyses (exact execution, on the limits' box) do not cover.
ccert: 1
name: ramp_envelope_too_small
robot:
  urdf: robots/arm_6dof.urdf
  active_joints: [joint2, joint3, joint5]
  locked: {joint1: 0.0, joint4: 0.0, joint6: 0.0}
control:
  level: velocity
  dt: 0.002          # 500 Hz [s]
  execution: linear_ramp
limits:
  position: {min: -1.0, max: 1.0}   # [rad]
  velocity: 1.5                     # ±1.5 rad/s
  acceleration: 2.0                 # ±2 rad/s²
environment:
  envelopes: {joint: 1.0e-6}        # e_j [rad]: too small for the ramp
estate_constraints:
  - builtin: f_P
  - builtin: f_V
  - builtin: f_A
control_constraints:
  - builtin: "F_P'"
  - builtin: F_V
  - builtin: F_A
initial:
  q: [0.0, 0.0, 0.6]
asb: none
