# Fixture: an obstacle mesh that does not exist, and one that exists but is not a mesh.
ccert: 1
name: bad_mesh_obstacle
robot:
  urdf: ../../../cases/robots/planar_3dof.urdf
control: {level: velocity, dt: 0.01, execution: exact}
limits: {position: from_urdf, velocity: from_urdf, acceleration: 2}
environment:
  obstacles:
    - name: missing
      shape: mesh
      mesh: meshes/missing.stl
    - name: not_a_mesh
      shape: mesh
      mesh: broken.urdf
estate_constraints: [{builtin: f_P}]
control_constraints: [{builtin: F_P}]
initial: {q: [0, 0, 0]}
asb: none
