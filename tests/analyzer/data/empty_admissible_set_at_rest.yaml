# Reproducer (issue 17): a joint at rest at q = 0 whose admissible set is already empty,
# because two user rows that do not read q contradict each other (u >= 0.5 and u <= 0.2).
# The best-effort braking from that state has no admissible control to brake with: it must
# end at once and report no overshoot (it used to drift for 10^6 steps, ~1799 rad).
ccert: 1
name: empty_admissible_set_at_rest
robot:
  chain:
    name: one_link
    joints:
      - {name: j0, link: l0, type: revolute, axis: [0, 0, 1]}
control:
  level: velocity
  dt: 0.002
  execution: exact
limits:
  position: {min: -1, max: 1}
  velocity: 1.5
  acceleration: 2
estate_constraints:
  - builtin: f_P
control_constraints:
  - builtin: "F_P'"
  - builtin: F_V
  - builtin: F_A
  - name: at_least_half
    for_each: joint
    expression: "u[j] >= 0.5"
  - name: at_most_fifth
    for_each: joint
    expression: "u[j] <= 0.2"
initial:
  q: [0]
asb: none
