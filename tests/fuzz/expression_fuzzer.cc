// libFuzzer target: random bytes into the constraint DSL's parser, binder and compiler with
// a fixed schema, then lowering, e-state evaluation and the direct tree walk of whatever
// compiled. Nothing may crash, hang or trip a sanitizer; bad input must give diagnostics.
// Input: byte 0 selects control/e-state and for_each; the rest is the expression, with an
// optional guard after a line "---".
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "constraints/constraint_set.h"

namespace {

using namespace ccert::constraints;  // NOLINT(build/namespaces): fuzz target

EStateSchema MakeSchema() {
  EStateSchema s;
  for (const char* name : {"shoulder", "elbow", "wrist"}) {
    s.joint_names.push_back(name);
    JointParameters p;
    p.q_min = -1, p.q_max = 1, p.qd_min = -1.5, p.qd_max = 1.5, p.qdd_min = -2, p.qdd_max = 2;
    p.has_position = p.has_velocity = p.has_acceleration = true;
    s.joint_limits.push_back(p);
  }
  s.dt = 0.01;
  s.params = {{"margin", 0.1, {}}, {"zero", 0.0, {}}};
  s.link_names = {"link5", "link6"};
  s.obstacle_names = {"wheel"};
  s.pairs = {{0, 0}, {1, 0}};
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > (std::size_t{1} << 16)) return 0;  // 64 KB: long sums too
  static const EStateSchema schema = MakeSchema();
  const std::uint8_t mode = data[0];
  std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  ConstraintSpec spec;
  spec.name = "fuzz";
  spec.where = {"fuzz.yaml", 1, 1};
  const size_t split = text.find("\n---\n");
  if (split != std::string::npos) {
    spec.when.text = text.substr(split + 5);
    spec.when.where = {"fuzz.yaml", 3, 9};
    spec.when.source_line = spec.when.text;
    text.resize(split);
  }
  spec.expression.text = text;
  spec.expression.where = {"fuzz.yaml", 2, 9};
  spec.expression.source_line = text;
  spec.for_each = (mode >> 1) % 3 == 0   ? ForEach::kNone
                  : (mode >> 1) % 3 == 1 ? ForEach::kJoint
                                         : ForEach::kPair;
  if (mode & 8) spec.params = {{"a", 0.5}};
  const bool control = (mode & 1) == 0;
  auto result =
      control ? CompileConstraints(schema, {spec}, {}) : CompileConstraints(schema, {}, {spec});
  const std::string message = result.diagnostics.Format();
  if (!result.ok()) {
    if (!result.diagnostics.has_errors()) __builtin_trap();  // no value must mean an error
    return 0;
  }
  const ConstraintSet& set = *result.value;
  (void)set.Describe();
  const std::vector<double> q{0.1, -0.9, 1.2}, qd{0.5, 0, -1.6}, qdd{0, 2, -0.1};
  const std::vector<double> d{0.4, -0.01}, jab{0.1, 0.2, 0.3, -0.4, 0.5, -0.6};
  const EStateView<double> sigma{q, qd, qdd, d, jab};
  const std::vector<double> u{0.3, -0.2, 0.1};
  auto rows = MakeControlRows<double>(set);
  LowerControlConstraints(set, sigma, &rows);
  for (int r = 0; r < set.num_rows(); ++r) (void)set.EvaluateRowDirect(r, sigma, u);
  auto values = MakeEStateValues<double>(set);
  EvaluateEStateConstraints(set, sigma, &values);
  for (int r = 0; r < set.num_checks(); ++r) (void)set.EvaluateCheckDirect(r, sigma);
  return 0;
}
