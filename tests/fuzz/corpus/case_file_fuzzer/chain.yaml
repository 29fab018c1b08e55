ccert: 1
name: base
robot:
  chain:
    name: two_link
    joints:
      - name: j1
        link: l1
        type: revolute
        axis: [0, 0, 1]
        collisions:
          - shape: capsule
            radius: 0.05
            length: 0.4
            origin: {xyz: [0.2, 0, 0], rpy: [0, 1.5707963267948966, 0]}
      - name: j2
        link: l2
        type: revolute
        origin: {xyz: [0.4, 0, 0]}
        axis: [0, 0, 1]
        collisions:
          - shape: sphere
            radius: 0.05
control:
  level: velocity
  dt: 0.01
  execution: exact
limits:
  position: {min: -1, max: 1}
  velocity: 1.5
  acceleration: 2
environment:
  obstacles:
    - name: post
      shape: sphere
      radius: 0.1
      pose: {xyz: [1, 1, 0]}
estate_constraints:
  - builtin: f_P
control_constraints:
  - builtin: F_P
  - builtin: F_O
initial:
  q: [0, 0]
asb: none
