# The mini arm's continuous joint3 with joint2: joint3 has no position limit (a warning), so
# only velocity and acceleration constraints apply to it.
ccert: 1
name: mini_continuous
robot:
  urdf: package://mini_description/urdf/mini.urdf
  active_joints: [joint2, joint3]
control:
  level: velocity
  dt: 0.001
  execution: exact
limits:
  from: joint_limits.yaml
estate_constraints:
  - builtin: f_V
control_constraints:
  - builtin: F_V
  - builtin: F_A
initial:
  q: [0, 0]
asb: none
