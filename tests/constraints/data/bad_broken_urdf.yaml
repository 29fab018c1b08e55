# Fixture: the URDF loader's diagnostics about robots it cannot build are passed through.
ccert: 1
name: bad_broken_urdf
robot:
  urdf: broken.urdf
control: {level: velocity, dt: 0.01, execution: exact}
limits: {position: from_urdf, velocity: from_urdf, acceleration: 2}
estate_constraints: [{builtin: f_P}]
control_constraints: [{builtin: F_P}]
initial: {q: [0]}
asb: none
