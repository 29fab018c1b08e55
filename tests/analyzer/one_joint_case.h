// The one-joint case file of the analyzer tests: the paper's case study 2 (±1 rad, ±2 rad/s²,
// 500 Hz) with a position constraint, F_V and F_A, the joint in flow style (tests add joints
// by replacing that line).
#pragma once

#include <string>

namespace ccert::analyzer::testing {

/// `initial` is the body of the case's `initial:` block, e.g. "  q: [0]\n".
inline std::string OneJointCase(const std::string& position_constraint, const std::string& initial,
                                double velocity = 1.5) {
  return R"yaml(ccert: 1
name: one_joint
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
  velocity: )yaml" +
         std::to_string(velocity) + R"yaml(
  acceleration: 2
estate_constraints:
  - builtin: f_P
control_constraints:
  - builtin: ")yaml" +
         position_constraint + R"yaml("
  - builtin: F_V
  - builtin: F_A
initial:
)yaml" + initial +
         "asb: none\n";
}

}  // namespace ccert::analyzer::testing
