# Fixture: a URDF path that does not exist (relative to this file).
ccert: 1
name: bad_missing_urdf
robot:
  urdf: robots/does_not_exist.urdf
control: {level: velocity, dt: 0.01, execution: exact}
limits: {position: from_urdf, velocity: from_urdf, acceleration: 2}
estate_constraints: [{builtin: f_P}]
control_constraints: [{builtin: F_P}]
initial: {q: [0]}
asb: none
