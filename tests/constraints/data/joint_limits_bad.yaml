joint_limits:
  joint1:
    has_velocity_limits: yes
    max_velocity: 2.0
    has_acceleration_limits: true
  joint2:
    has_velocity_limits: true
    max_velocity: -2
    has_acceleration_limits: true
    max_acceleration: 7.5
    max_accel: 3
  finger_joint:
    has_velocity_limits: true
    max_velocity: 0.1
