# The mini arm of ros_ws (by package://) with its MoveIt joint limits: every limit from
# joint_limits.yaml, joint1's position from its URDF <safety_controller>.
ccert: 1
name: mini_from_ros
robot:
  urdf: package://mini_description/urdf/mini.urdf
  active_joints: [joint1, joint2]
control:
  level: velocity
  dt: 0.001
  execution: exact
limits:
  from: joint_limits.yaml
  position: {joint1: from_urdf_soft}
estate_constraints:
  - builtin: f_P
  - builtin: f_V
control_constraints:
  - builtin: "F_P'"
  - builtin: F_V
  - builtin: F_A
initial:
  q: [0, 0]
asb: none
