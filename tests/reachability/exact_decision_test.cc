// Exact decisions where intervals find a margin of exactly 0 (reachability/internal/
// exact_decision.h). A shifted braking bound u ≤ max(0, sqrt(2 a d) − a δt) forces u ≤ 0 once
// d ≤ a δt²/2, so at d = 0 the conclusion q' ≤ q_max holds with equality: intervals end the
// induction as "tight", the exact step certifies it, and the certificate's exact leaves are
// decided again when it is re-checked.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "reachability/certificate.h"
#include "reachability/joint_induction.h"
#include "tests/reachability/joint_test_cases.h"

namespace ccert::reachability {
namespace {

using testing::Builtin;
using testing::Compile;
using testing::JointLimits;
using testing::OneJointSchema;
using testing::RestAtZero;
using testing::UserRow;

struct Problem {
  constraints::EStateSchema schema;
  constraints::ConstraintSet set;
  JointSystem system;
};

// {shifted bound, F_V, F_A} on one joint.
Problem Shifted(const JointLimits& limits) {
  Problem p{OneJointSchema(limits), {}, {}};
  p.set = Compile(p.schema,
                  {UserRow("shift_upper",
                           "u[j] <= max(0, sqrt(2 * abs(qdd_min[j]) * max(q_max[j] - q[j], 0)) - "
                           "abs(qdd_min[j]) * dt)"),
                   UserRow("shift_lower",
                           "u[j] >= -max(0, sqrt(2 * abs(qdd_max[j]) * max(q[j] - q_min[j], 0)) - "
                           "abs(qdd_max[j]) * dt)"),
                   Builtin("F_V"), Builtin("F_A")});
  p.system = ExtractJointSystems(p.set, p.schema).joints[0];
  return p;
}

InductionResult Prove(const Problem& p, bool exact) {
  InductionOptions options;
  options.max_k = 1;
  options.max_boxes = 400'000;
  options.exact_decisions = exact;
  return ProveJointCompatibility(p.set, p.system, RestAtZero(), options);
}

TEST(ExactDecision, AShiftedBrakingBoundIsCertifiedOnlyWithTheExactStep) {
  JointLimits asymmetric;
  asymmetric.q_min = -0.4, asymmetric.q_max = 1.7;
  asymmetric.qd_min = -1.0, asymmetric.qd_max = 2.5;
  asymmetric.qdd_min = -3.0, asymmetric.qdd_max = 5.0;
  asymmetric.dt = 0.001;
  for (const JointLimits& limits : {JointLimits{}, asymmetric}) {
    SCOPED_TRACE("dt = " + std::to_string(limits.dt));
    const Problem p = Shifted(limits);
    const InductionResult without = Prove(p, false);
    EXPECT_EQ(without.status, InductionStatus::kTight) << without.reason;
    const InductionResult with = Prove(p, true);
    ASSERT_EQ(with.status, InductionStatus::kProved) << with.reason;
    EXPECT_GT(with.step.exact_leaves, 0);
    EXPECT_EQ(with.step.min_margin_proved, 0.0);
    // The tree re-checks: its exact leaves are decided again.
    const TreeCheck check = CheckProofTree(p.set, p.system, p.system.domain, 1, with.step.tree);
    EXPECT_TRUE(check.ok) << check.error;
    EXPECT_EQ(check.exact_leaves, with.step.exact_leaves);
  }
}

TEST(ExactDecision, TheReCheckRejectsAnExactLeafThatIsNotProved) {
  const Problem p = Shifted({});
  const InductionResult r = Prove(p, true);
  ASSERT_EQ(r.status, InductionStatus::kProved) << r.reason;
  // An exact leaf in place of a proved one (intervals prove it, exact arithmetic need not):
  // the whole domain as one exact leaf is not multilinear, and is rejected.
  ProofNode root;
  root.kind = ProofNode::kExact;
  const TreeCheck whole = CheckProofTree(p.set, p.system, p.system.domain, 1, {root});
  EXPECT_FALSE(whole.ok);
  EXPECT_NE(whole.error.find("exactly decided leaf"), std::string::npos) << whole.error;
  // An exact leaf claimed as a proved one: intervals cannot prove it.
  std::vector<ProofNode> tampered = r.step.tree;
  bool replaced = false;
  for (ProofNode& n : tampered)
    if (!replaced && n.kind == ProofNode::kExact) {
      n.kind = ProofNode::kProved;
      replaced = true;
    }
  ASSERT_TRUE(replaced);
  const TreeCheck check = CheckProofTree(p.set, p.system, p.system.domain, 1, tampered);
  EXPECT_FALSE(check.ok);
  EXPECT_NE(check.error.find("not proved on re-analysis"), std::string::npos) << check.error;
}

TEST(ExactDecision, ExactLeavesAreWrittenAndReadAsE) {
  const Problem p = Shifted({});
  const InductionResult r = Prove(p, true);
  ASSERT_EQ(r.status, InductionStatus::kProved) << r.reason;
  const auto cert = CertificateOf(p.system, r);
  ASSERT_TRUE(cert);
  const std::string text = FormatJointProofs({*cert});
  EXPECT_NE(text.find('E'), std::string::npos);
  const auto parsed = ParseJointProofs(text, "cert.txt", 1);
  ASSERT_TRUE(parsed.ok()) << parsed.diagnostics.Format();
  ASSERT_EQ(parsed.value->size(), 1u);
  const auto& step = (*parsed.value)[0].obligations.back();
  long exact = 0;
  for (const ProofNode& n : step) exact += n.kind == ProofNode::kExact;
  EXPECT_EQ(exact, r.step.exact_leaves);
  const TreeCheck check = CheckProofTree(p.set, p.system, p.system.domain, 1, step);
  EXPECT_TRUE(check.ok) << check.error;
}

}  // namespace
}  // namespace ccert::reachability
