// User expressions compile to the rows a(σ)·u ≤ b(σ) they mean: coefficients derived
// symbolically, orientation of `>=`, for_each expansion, guards, min_over and e-state checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "constraints/constraint_set.h"

namespace ccert::constraints {
namespace {

EStateSchema Schema() {
  EStateSchema s;
  for (const char* name : {"shoulder", "elbow", "wrist"}) {
    s.joint_names.push_back(name);
    JointParameters p;
    p.q_min = -1, p.q_max = 1, p.qd_min = -1.5, p.qd_max = 1.5, p.qdd_min = -2, p.qdd_max = 2;
    p.has_position = p.has_velocity = p.has_acceleration = true;
    s.joint_limits.push_back(p);
  }
  s.dt = 0.01;
  s.link_names = {"link5", "link6"};
  s.obstacle_names = {"wheel"};
  s.pairs = {{0, 0}, {1, 0}};
  s.params = {{"margin", 0.1, {}}};
  return s;
}

ConstraintSpec User(const std::string& text, ForEach for_each = ForEach::kNone) {
  ConstraintSpec spec;
  spec.name = "mine";
  spec.expression.text = text;
  spec.expression.where = {"case.yaml", 30, 14};
  spec.where = {"case.yaml", 29, 5};
  spec.for_each = for_each;
  return spec;
}

struct State {
  std::vector<double> q{0.1, -0.2, 0.3}, qd{0.5, 0.0, -0.5}, qdd{0, 0, 0};
  std::vector<double> distance{0.4, 0.2};
  std::vector<double> jab{0.1, 0.2, 0.3, -0.4, 0.5, -0.6};
  EStateView<double> View() const { return {q, qd, qdd, distance, jab}; }
};

ConstraintSet Compile(const std::vector<ConstraintSpec>& control,
                      const std::vector<ConstraintSpec>& estate = {}) {
  auto result = CompileConstraints(Schema(), control, estate);
  EXPECT_TRUE(result.ok()) << result.diagnostics.Format();
  return result.ok() ? *result.value : ConstraintSet();
}

TEST(Lowering, DerivesEveryCoefficientOfAnAffineExpression) {
  const ConstraintSet set =
      Compile({User("2*u[shoulder] - 0.5*u[1] + jab(link6, wheel, elbow)*u[0] <= margin + "
                    "distance(link6, wheel)/dt")});
  ASSERT_EQ(set.num_rows(), 1);
  const State s;
  auto rows = MakeControlRows<double>(set);
  LowerControlConstraints(set, s.View(), &rows);
  EXPECT_DOUBLE_EQ(rows.a[0], 2.0 + 0.5);
  EXPECT_DOUBLE_EQ(rows.a[1], -0.5);
  EXPECT_DOUBLE_EQ(rows.a[2], 0.0);
  EXPECT_NEAR(rows.b[0], 0.1 + 0.2 / 0.01, 1e-12);
  const RowInfo& info = set.rows()[0];
  EXPECT_EQ(info.label, "mine");
  EXPECT_EQ(info.u_joints, (std::vector<int>{0, 1}));
  EXPECT_TRUE(info.reads_geometry);
  EXPECT_EQ(info.where.line, 29);
  EXPECT_EQ(info.expanded,
            "2 * u[0] - 0.5 * u[1] + jab(link6, wheel, 1) * u[0] <= margin + "
            "distance(link6, wheel) / dt");
}

TEST(Lowering, GreaterEqualIsTurnedIntoALessEqualRow) {
  const ConstraintSet set = Compile({User("u[2] - q[2] >= -1")});
  auto rows = MakeControlRows<double>(set);
  LowerControlConstraints(set, State().View(), &rows);
  EXPECT_DOUBLE_EQ(rows.a[2], -1.0);  // -u ≤ 1 - q
  EXPECT_NEAR(rows.b[0], 1.0 - 0.3, 1e-15);
}

TEST(Lowering, ForEachJointExpandsOverTheListedJoints) {
  ConstraintSpec spec = User("u[j] <= qd[j] + qdd_max[j] * dt", ForEach::kJoint);
  spec.joints = {"wrist", "shoulder"};
  const ConstraintSet set = Compile({spec});
  ASSERT_EQ(set.num_rows(), 2);
  EXPECT_EQ(set.rows()[0].label, "mine(wrist)");
  EXPECT_EQ(set.rows()[0].expanded, "u[2] <= qd[2] + qdd_max[2] * dt");
  EXPECT_EQ(set.rows()[1].joint, 0);
  EXPECT_EQ(set.rows()[1].state_joints, (std::vector<int>{0}));
  auto rows = MakeControlRows<double>(set);
  LowerControlConstraints(set, State().View(), &rows);
  EXPECT_DOUBLE_EQ(rows.a[2], 1.0);
  EXPECT_NEAR(rows.b[0], -0.5 + 0.02, 1e-15);
  EXPECT_NEAR(rows.b[1], 0.5 + 0.02, 1e-15);
}

TEST(Lowering, ForEachPairUsesTheCurrentPair) {
  ConstraintSpec spec =
      User("jab_u() + jab(0) * u[0] <= (distance() - margin) / dt", ForEach::kPair);
  const ConstraintSet set = Compile({spec});
  ASSERT_EQ(set.num_rows(), 2);
  EXPECT_EQ(set.rows()[1].label, "mine(link6, wheel)");
  EXPECT_EQ(set.rows()[1].expanded,
            "jab_u(link6, wheel) + jab(link6, wheel, 0) * u[0] <= (distance(link6, wheel) - "
            "margin) / dt");
  auto rows = MakeControlRows<double>(set);
  LowerControlConstraints(set, State().View(), &rows);
  EXPECT_DOUBLE_EQ(rows.a[3], 2 * -0.4);
  EXPECT_DOUBLE_EQ(rows.a[4], 0.5);
  EXPECT_NEAR(rows.b[1], (0.2 - 0.1) / 0.01, 1e-12);
}

TEST(Lowering, MinOverAConstantRangeTakesTheSmallestTerm) {
  const ConstraintSet set = Compile({User("u[0] <= min_over(m, 0, 3, (q[0] - m)^2)")});
  State s;
  s.q[0] = 2.4;  // terms 5.76, 1.96, 0.16, 0.36
  auto rows = MakeControlRows<double>(set);
  LowerControlConstraints(set, s.View(), &rows);
  EXPECT_NEAR(rows.b[0], 0.16, 1e-12);
}

// A `let` read several times (and any repeated sub-expression) is computed once per program:
// stored in a temporary and loaded again, in the main program and in a min_over body alike.
// The value is the direct evaluation's, in double and interval arithmetic.
TEST(Lowering, ARepeatedSubExpressionIsComputedOnce) {
  const ConstraintSet set =
      Compile({User("let d = sqrt(1 + q[0]^2); u[0] <= d * d + d / (1 + d) + "
                    "min_over(m, 0, 2, (q[1] + m) * (q[1] + m) - (q[1] + m))")});
  ASSERT_EQ(set.num_rows(), 1);
  const ProgramStore& store = set.store();
  int stores = 0, loads = 0, sqrts = 0;
  for (const Instruction& ins : store.code) {
    stores += ins.op == OpCode::kStore ? 1 : 0;
    loads += ins.op == OpCode::kLoad ? 1 : 0;
    sqrts += ins.op == OpCode::kSqrt ? 1 : 0;
  }
  EXPECT_EQ(sqrts, 1);
  EXPECT_GE(stores, 2);  // d, and q[1] + m in the body
  EXPECT_GE(loads, 4);   // d three more times, q[1] + m twice
  State s;
  s.q[0] = 0.7, s.q[1] = -1.3;
  auto rows = MakeControlRows<double>(set);
  LowerControlConstraints(set, s.View(), &rows);
  const double d = std::sqrt(1 + 0.49);
  double best = 1e300;
  for (int m = 0; m <= 2; ++m) best = std::min(best, (-1.3 + m) * (-1.3 + m) - (-1.3 + m));
  EXPECT_NEAR(rows.b[0], d * d + d / (1 + d) + best, 1e-12);
  const double zero[3] = {0, 0, 0};
  EXPECT_NEAR(set.EvaluateRowDirect(0, s.View(), zero).residual, -rows.b[0], 1e-12);
}

TEST(Lowering, GuardSwitchesTheRowOffWhereItDoesNotHold) {
  ConstraintSpec spec = User("u[0] <= 0");
  spec.when.text = "q[0] >= 0.5";
  spec.when.where = {"case.yaml", 31, 12};
  const ConstraintSet set = Compile({spec});
  EXPECT_EQ(set.rows()[0].guard, "q[0] >= 0.5");
  State s;
  auto rows = MakeControlRows<double>(set);
  LowerControlConstraints(set, s.View(), &rows);
  EXPECT_EQ(rows.active[0], Truth::kFalse);
  EXPECT_EQ(rows.b[0], std::numeric_limits<double>::infinity());
  s.q[0] = 0.7;
  LowerControlConstraints(set, s.View(), &rows);
  EXPECT_EQ(rows.active[0], Truth::kTrue);
  EXPECT_EQ(rows.a[0], 1.0);
  EXPECT_EQ(rows.b[0], 0.0);
}

TEST(EStateChecks, ReportTheirValueAndWhetherTheyHold) {
  const ConstraintSet set =
      Compile({User("u[0] <= 1")}, {User("q[0] - q[1] <= 0.25"), User("qd[2] >= -0.4")});
  ASSERT_EQ(set.num_checks(), 2);
  auto values = MakeEStateValues<double>(set);
  EvaluateEStateConstraints(set, State().View(), &values);
  EXPECT_NEAR(values.value[0], 0.3 - 0.25, 1e-15);
  EXPECT_EQ(values.satisfied[0], Truth::kFalse);
  EXPECT_NEAR(values.value[1], -0.4 + 0.5, 1e-15);
  EXPECT_EQ(values.satisfied[1], Truth::kFalse);
}

TEST(ConstraintSet, CopiesLowerIdentically) {
  const ConstraintSet set = Compile({User("u[0] + u[1] <= sqrt(abs(q[0]))")});
  const ConstraintSet copy = set;  // NOLINT(performance-unnecessary-copy-initialization)
  auto a = MakeControlRows<double>(set), b = MakeControlRows<double>(copy);
  LowerControlConstraints(set, State().View(), &a);
  LowerControlConstraints(copy, State().View(), &b);
  EXPECT_EQ(a.b, b.b);
  EXPECT_EQ(a.a, b.a);
  const double u[3] = {0.2, 0.3, 0.0};
  EXPECT_NEAR(copy.EvaluateRowDirect(0, State().View(), u).residual, 0.5 - std::sqrt(0.1), 1e-15);
}

}  // namespace
}  // namespace ccert::constraints
