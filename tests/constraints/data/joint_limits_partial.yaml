joint_limits:
  joint1:
    has_velocity_limits: true
    max_velocity: 2.0
    has_acceleration_limits: false
    max_acceleration: 0
    has_jerk_limits: true
    max_jerk: 7500.0
  joint2:
    max_velocity: 2.0
    has_acceleration_limits: true
    max_acceleration: 7.5
  finger_joint:
    has_velocity_limits: true
    max_velocity: 0.1
