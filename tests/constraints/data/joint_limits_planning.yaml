# The same limits under robot_description_planning (a ros2_control / MoveIt 2 parameter file).
robot_description_planning:
  joint_limits:
    joint1:
      has_velocity_limits: true
      max_velocity: 2.0
      has_acceleration_limits: true
      max_acceleration: 15.0
    joint2:
      has_velocity_limits: true
      max_velocity: 2.0
      has_acceleration_limits: true
      max_acceleration: 7.5
