# Fixture: several independent mistakes, all reported at once (exit code 2).
ccert: 1
name: bad_many_errors
robot:
  urdf: ../../../cases/robots/planar_3dof.urdf
control:
  level: velocity
  dt: 0
  execution: exact
limits:
  position: {min: 1, max: -1}
  velocity: -1.5
  acceleration: .inf
  jrek: 10
environment:
  obstacles:
    - name: wall
      shape: box
      size: [1, 1]
estate_constraints:
  - builtin: f_P
control_constraints:
  - builtin: "F_P'"
    joints: [joint1, joint9]
  - name: mine
    for_each: joint
    expression: "u[j] <= qd_maxx[j]"
initial:
  q: [0, 0]
asb: {kind: mixable}
