# 11 — A planar 3-DOF arm of our own (robots/planar_3dof.urdf) reaching toward a wall, with
# {F_P', F_V, F_A, F_O}: the same conflict as case study 3 on another robot. Moving toward
# the wall at speed, the obstacle row F_O (eq 22) asks for an approach speed the joints'
# acceleration limits F_A cannot shed in one step, so the admissible set becomes empty
# before the wall (Prop. 5). No reformulation is known and no ASB is configured: the
# expected verdict is asb_required, with a replayed path from the initial state.
ccert: 1
name: planar_wall_conflict
robot:
  urdf: robots/planar_3dof.urdf
control:
  level: velocity
  dt: 0.002          # 500 Hz [s]
  execution: exact
limits:
  position: {min: -1.5, max: 1.5}   # [rad]
  velocity: 1.5                     # ±1.5 rad/s
  acceleration: 2.0                 # ±2 rad/s²
environment:
  obstacles:
    - name: wall
      shape: box
      size: [0.2, 3.0, 0.5]          # a wall 0.2 m thick, its face at x = 1.0 m
      pose: {xyz: [1.1, 0.0, 0.0]}
estate_constraints:
  - builtin: f_P
  - builtin: f_V
  - builtin: f_A
  - builtin: f_O
control_constraints:
  - builtin: "F_P'"
  - builtin: F_V
  - builtin: F_A
  - builtin: F_O
initial:
  q: [1.2, -0.6, -0.6]   # folded, the tool 0.35 m from the wall, at rest
asb: none
