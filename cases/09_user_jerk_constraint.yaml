# 09 — A user-written constraint: a joint jerk limit (future work in the paper, Sect. 6)
# added to {F_P', F_V, F_A}, written in the constraint DSL rather than with the built-in F_J.
# At the velocity level q̈(k+1) = (u - qd) / dt, so the jerk of the next step is
# ((u - qd) / dt - qdd) / dt; it needs qdd in the e-state (initial.qdd) and limits.jerk.
# Demonstrates for_each, the limit names of the DSL (qddd_max[j]) and a user parameter.
ccert: 1
name: user_jerk_constraint
robot:
  urdf: robots/arm_6dof.urdf
control:
  level: velocity
  dt: 0.002          # [s]
  execution: exact
limits:
  position: {min: -1.0, max: 1.0}   # [rad]
  velocity: 1.5                     # ±1.5 rad/s
  acceleration: 2.0                 # ±2 rad/s²
  jerk: 100.0                       # ±100 rad/s³
params:
  jerk_scale: 0.8                   # use 80 % of the jerk limit
estate_constraints:
  - builtin: f_P
  - builtin: f_V
  - builtin: f_A
control_constraints:
  - builtin: "F_P'"
  - builtin: F_V
  - builtin: F_A
  - name: jerk_upper
    for_each: joint
    expression: "((u[j] - qd[j]) / dt - qdd[j]) / dt <= jerk_scale * qddd_max[j]"
  - name: jerk_lower
    for_each: joint
    expression: "((u[j] - qd[j]) / dt - qdd[j]) / dt >= jerk_scale * qddd_min[j]"
initial:
  q: [0, 0, 0, 0, 0, 0]
  qd: [0, 0, 0, 0, 0, 0]
  qdd: [0, 0, 0, 0, 0, 0]
asb: none
