// The built-in constraints reproduce DESIGN.md §2's reference values, and every built-in
// lowers to rows equal to the direct evaluation of its expression.
#include "constraints/prelude.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "constraints/constraint_set.h"

namespace ccert::constraints {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One joint with the paper's limits (±1 rad, ±1.5 rad/s, ±2 rad/s², jerk ±50 rad/s³).
EStateSchema PaperSchema(int joints, double dt) {
  EStateSchema s;
  for (int i = 0; i < joints; ++i) {
    s.joint_names.push_back("j" + std::to_string(i + 1));
    JointParameters p;
    p.q_min = -1.0, p.q_max = 1.0, p.qd_min = -1.5, p.qd_max = 1.5;
    p.qdd_min = -2.0, p.qdd_max = 2.0, p.qddd_min = -50.0, p.qddd_max = 50.0;
    p.has_position = p.has_velocity = p.has_acceleration = p.has_jerk = true;
    s.joint_limits.push_back(p);
  }
  s.dt = dt;
  s.link_names = {"link5", "link6"};
  s.obstacle_names = {"wheel", "wall"};
  for (int l = 0; l < 2; ++l)
    for (int o = 0; o < 2; ++o) s.pairs.push_back({l, o});
  return s;
}

ConstraintSpec Spec(const std::string& builtin) {
  ConstraintSpec spec;
  spec.builtin = builtin;
  spec.where = {"case.yaml", 7, 5};
  if (builtin == "F_C") spec.params = {{"a", 0.5}, {"d_s", 0.07}, {"d_i", 0.15}};
  return spec;
}

ConstraintSet CompileOne(const EStateSchema& schema, const std::string& builtin) {
  const Builtin* b = FindBuiltin(builtin);
  EXPECT_NE(b, nullptr) << builtin;
  std::vector<ConstraintSpec> control, estate;
  (b->kind == ConstraintKind::kControl ? control : estate).push_back(Spec(builtin));
  auto result = CompileConstraints(schema, control, estate);
  EXPECT_TRUE(result.ok()) << result.diagnostics.Format();
  return result.ok() ? *result.value : ConstraintSet();
}

// A single-joint e-state.
struct State {
  std::vector<double> q, qd, qdd, distance, jab;
  EStateView<double> View() const { return {q, qd, qdd, distance, jab}; }
};

State OneJoint(double q, double qd, double qdd = 0.0) {
  return {{q}, {qd}, {qdd}, {0.3, 0.3, 0.3, 0.3}, {0.5, 0.5, 0.5, 0.5}};
}

// Lowers `builtin` for one joint at σ and returns the bound of row `side` as an inequality
// on u: upper rows give u ≤ b, lower rows (a = −1) give u ≥ −b.
double BoundOnU(const std::string& builtin, const State& s, RowSide side, double dt = 0.01) {
  const EStateSchema schema = PaperSchema(1, dt);
  const ConstraintSet set = CompileOne(schema, builtin);
  ControlRows<double> rows = MakeControlRows<double>(set);
  LowerControlConstraints(set, s.View(), &rows);
  for (int r = 0; r < set.num_rows(); ++r) {
    if (set.rows()[static_cast<size_t>(r)].side != side) continue;
    const double a = rows.a[static_cast<size_t>(r)];
    const double b = rows.b[static_cast<size_t>(r)];
    return b / a;
  }
  ADD_FAILURE() << "no row";
  return 0.0;
}

TEST(NaiveWitness, PositionLimitNeedsAtMostOneRadPerSecond) {
  EXPECT_NEAR(BoundOnU("F_P", OneJoint(0.99, 1.5), RowSide::kUpper), 1.0, 1e-9);
}

TEST(NaiveWitness, AccelerationLimitNeedsAtLeast1Point48) {
  EXPECT_NEAR(BoundOnU("F_A", OneJoint(0.99, 1.5), RowSide::kLower), 1.48, 1e-9);
}

TEST(BrakingBound, ReachesZeroAtEighthOfADeltaTSquared) {
  const double dt = 0.01, d = 2.0 * dt * dt / 8.0;  // eq 30
  EXPECT_NEAR(BoundOnU("F_P'", OneJoint(1.0 - d, 0.0), RowSide::kUpper), 0.0, 1e-9);
  EXPECT_NEAR(BoundOnU("F_P'", OneJoint(-1.0 + d, 0.0), RowSide::kLower), 0.0, 1e-9);
  // Inside that margin the bound is negative: the joint must move away.
  EXPECT_LT(BoundOnU("F_P'", OneJoint(1.0 - d / 2, 0.0), RowSide::kUpper), 0.0);
}

// The built-in is written with r − 1.5e + 1.5e²/(r + e) and r (1 − 1.5e/(r + e)) (r =
// sqrt(2|q̈| d), e = |q̈| δt), which the interval analysis encloses far more tightly; each form
// must be eq 26 (and its mirror) as printed: (d + (s² − s)|q̈|δt²/2) / ((s + 1) δt) with
// s = r / e, on both sides of the limit. `form` 0 keeps the built-in's text (a double
// evaluation reads the first form of equal_forms), 1 and 2 replace equal_forms(A, B) by A, B.
std::string FormOf(std::string_view text, int form) {
  std::string s(text);
  if (form == 0) return s;
  const std::string call = "equal_forms(";
  for (size_t at = s.find(call); at != std::string::npos; at = s.find(call)) {
    size_t i = at + call.size(), comma = 0;
    int depth = 0;
    for (; i < s.size(); ++i) {
      if (s[i] == '(') ++depth;
      if (s[i] == ')' && depth-- == 0) break;
      if (s[i] == ',' && depth == 0) comma = i;
    }
    const size_t first = at + call.size();
    const std::string chosen =
        form == 1 ? s.substr(first, comma - first) : s.substr(comma + 1, i - comma - 1);
    s = s.substr(0, at) + "(" + chosen + ")" + s.substr(i + 1);
  }
  return s;
}

// F_P' of `side` at σ with the built-in's text in form `form` (FormOf), as a bound on u.
double BrakingBoundForm(const State& s, RowSide side, double dt, int form) {
  const Builtin* b = FindBuiltin("F_P'");
  const BuiltinInequality& in = b->inequalities[side == RowSide::kUpper ? 0 : 1];
  EXPECT_EQ(in.side == BuiltinInequality::Side::kUpper, side == RowSide::kUpper);
  EXPECT_EQ(std::string(in.text).find("equal_forms(") != std::string::npos, true);
  ConstraintSpec spec;
  spec.name = "braking_form";
  spec.expression.text = FormOf(in.text, form);
  spec.expression.where = {"case.yaml", 7, 5};
  spec.expression.source_line = spec.expression.text;
  spec.for_each = ForEach::kJoint;
  spec.where = {"case.yaml", 7, 5};
  auto compiled = CompileConstraints(PaperSchema(1, dt), {spec}, {});
  EXPECT_TRUE(compiled.ok()) << compiled.diagnostics.Format();
  if (!compiled.ok()) return 0.0;
  ControlRows<double> rows = MakeControlRows<double>(*compiled.value);
  LowerControlConstraints(*compiled.value, s.View(), &rows);
  return rows.b[0] / rows.a[0];
}

TEST(BrakingBound, EqualsEquation26AsPrinted) {
  for (double dt : {0.01, 0.002, 0.001}) {
    for (double d : {-0.01, -1e-7, 0.0, 1e-9, 1e-7, 2.5e-5, 1e-3, 0.1, 0.5625, 1.0, 1.999}) {
      const double acc = 2.0, s = std::sqrt(2.0 * acc * std::max(d, 0.0)) / (acc * dt);
      const double printed = (d + 0.5 * (s * s - s) * acc * dt * dt) / ((s + 1.0) * dt);
      const double tolerance = 1e-12 * std::max(1.0, std::fabs(printed));
      EXPECT_NEAR(BoundOnU("F_P'", OneJoint(1.0 - d, 0.0), RowSide::kUpper, dt), printed, tolerance)
          << "dt " << dt << " d " << d;
      EXPECT_NEAR(BoundOnU("F_P'", OneJoint(-1.0 + d, 0.0), RowSide::kLower, dt), -printed,
                  tolerance)
          << "dt " << dt << " d " << d;
      for (int form = 1; form <= 2; ++form) {
        EXPECT_NEAR(BrakingBoundForm(OneJoint(1.0 - d, 0.0), RowSide::kUpper, dt, form), printed,
                    tolerance)
            << "form " << form << " dt " << dt << " d " << d;
        EXPECT_NEAR(BrakingBoundForm(OneJoint(-1.0 + d, 0.0), RowSide::kLower, dt, form), -printed,
                    tolerance)
            << "form " << form << " dt " << dt << " d " << d;
      }
    }
  }
}

TEST(BrakingBound, FarFromTheLimitIsAboutAccelerationTimesDeltaTMoreConservative) {
  // d = 0.5625 (continuous braking speed 1.5): F_P' = 1.1175 / 0.76, F_P* = 1.49.
  const State s = OneJoint(1.0 - 0.5625, 0.0);
  const double braking = BoundOnU("F_P'", s, RowSide::kUpper);
  EXPECT_NEAR(braking, 1.1175 / 0.76, 1e-9);
  EXPECT_NEAR(BoundOnU("F_P*", s, RowSide::kUpper) - braking, 2.0 * 0.01, 0.1 * 2.0 * 0.01);
}

TEST(ExactBrakingBound, MatchesDesignReferenceValues) {
  EXPECT_NEAR(BoundOnU("F_P*", OneJoint(1.0 - 0.5625, 0.0), RowSide::kUpper), 1.49, 1e-9);
  EXPECT_NEAR(BoundOnU("F_P*", OneJoint(1.0 - 0.1, 0.0), RowSide::kUpper), 0.6225, 1e-9);
  EXPECT_NEAR(BoundOnU("F_P*", OneJoint(1.0 - 0.0149, 0.0), RowSide::kUpper), 0.234166667, 1e-9);
  // Mirror image at the lower limit.
  EXPECT_NEAR(BoundOnU("F_P*", OneJoint(-1.0 + 0.1, 0.0), RowSide::kLower), -0.6225, 1e-9);
}

TEST(ExactBrakingBound, EqualsTheMinimumOverEveryStepCount) {
  const double dt = 0.01, acc = 2.0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> distance(-0.05, 1.5);
  for (int trial = 0; trial < 200; ++trial) {
    const double d = distance(rng);
    double expected = kInf;
    for (int m = 0; m < 2000; ++m)
      expected = std::min(expected, (d + acc * dt * dt * m * (m + 1) / 2.0) / ((m + 1) * dt));
    EXPECT_NEAR(BoundOnU("F_P*", OneJoint(1.0 - d, 0.0), RowSide::kUpper), expected, 1e-9)
        << "d = " << d;
  }
}

TEST(ExactBrakingBound, IsNeverMoreConservativeThanTheBrakingBound) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> distance(0.0, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    const State s = OneJoint(1.0 - distance(rng), 0.0);
    EXPECT_GE(BoundOnU("F_P*", s, RowSide::kUpper) + 1e-12, BoundOnU("F_P'", s, RowSide::kUpper));
  }
}

TEST(ObstacleConstraint, BoundsTheApproachSpeedByDistanceOverDeltaT) {
  const EStateSchema schema = PaperSchema(2, 0.01);
  const ConstraintSet set = CompileOne(schema, "F_O");
  ASSERT_EQ(set.num_rows(), 4);
  State s{{0, 0}, {0, 0}, {0, 0}, {0.3, 0.2, 0.1, 0.05}, {1, 2, 3, 4, 5, 6, 7, 8}};
  ControlRows<double> rows = MakeControlRows<double>(set);
  LowerControlConstraints(set, s.View(), &rows);
  EXPECT_EQ(set.rows()[3].label, "F_O(link6, wall)");
  EXPECT_DOUBLE_EQ(rows.a[6], 7.0);
  EXPECT_DOUBLE_EQ(rows.a[7], 8.0);
  EXPECT_NEAR(rows.b[3], 5.0, 1e-12);
}

TEST(VelocityDamper, IsInactiveBeyondTheInfluenceDistance) {
  const EStateSchema schema = PaperSchema(1, 0.01);
  const ConstraintSet set = CompileOne(schema, "F_C");
  State s{{0}, {0}, {0}, {0.2, 0.11, 0.15, 0.07}, {1, 1, 1, 1}};
  ControlRows<double> rows = MakeControlRows<double>(set);
  LowerControlConstraints(set, s.View(), &rows);
  EXPECT_EQ(rows.active[0], Truth::kFalse);
  EXPECT_EQ(rows.b[0], kInf);
  EXPECT_EQ(rows.a[0], 0.0);
  EXPECT_EQ(rows.active[1], Truth::kTrue);
  EXPECT_NEAR(rows.b[1], 0.5 * (0.11 - 0.07) / (0.15 - 0.07), 1e-12);
  EXPECT_NEAR(rows.b[2], 0.5, 1e-12);  // at d = d_i the damper is active
  EXPECT_NEAR(rows.b[3], 0.0, 1e-12);  // at d = d_s no approach is allowed
}

TEST(JerkLimit, IsAffineWithCoefficientOneOverDeltaTSquared) {
  const double dt = 0.01;
  State s = OneJoint(0.0, 0.3, 1.2);
  // ((u - qd)/dt - qdd)/dt <= jmax  <=>  u <= qd + qdd dt + jmax dt².
  EXPECT_NEAR(BoundOnU("F_J", s, RowSide::kUpper), 0.3 + 1.2 * dt + 50.0 * dt * dt, 1e-12);
  EXPECT_NEAR(BoundOnU("F_J", s, RowSide::kLower), 0.3 + 1.2 * dt - 50.0 * dt * dt, 1e-12);
}

TEST(EStateConstraints, ReportValueAndSatisfaction) {
  const EStateSchema schema = PaperSchema(1, 0.01);
  const ConstraintSet set = CompileOne(schema, "f_P");
  EStateValues<double> values = MakeEStateValues<double>(set);
  EvaluateEStateConstraints(set, OneJoint(1.25, 0.0).View(), &values);
  ASSERT_EQ(set.num_checks(), 2);
  EXPECT_NEAR(values.value[0], 0.25, 1e-12);
  EXPECT_EQ(values.satisfied[0], Truth::kFalse);
  EXPECT_NEAR(values.value[1], -2.25, 1e-12);
  EXPECT_EQ(values.satisfied[1], Truth::kTrue);
}

TEST(Prelude, JerkEStateConstraintIsReportedAsUnavailable) {
  ConstraintSpec spec = Spec("f_J");
  auto result = CompileConstraints(PaperSchema(1, 0.01), {}, {spec});
  EXPECT_EQ(result.diagnostics.Format(),
            "case.yaml:7:5: error: built-in `f_J` is not available: the jerk is not part of the "
            "e-state at one instant (it depends on the next control); use the control "
            "constraint F_J\n");
}

TEST(Prelude, EveryBuiltinCarriesAnEquationOrIsMarkedBeyondThePaper) {
  for (const Builtin& b : Builtins()) {
    EXPECT_FALSE(b.description.empty()) << b.name;
    if (b.name != "F_J" && b.name != "f_J") {
      EXPECT_FALSE(b.equation.empty()) << b.name;
    }
  }
}

TEST(Prelude, DescribeListsExpandedTextEquationAndLocation) {
  const ConstraintSet set = CompileOne(PaperSchema(1, 0.01), "F_P");
  EXPECT_EQ(set.Describe(),
            "case.yaml:7:5: control F_P(j1, upper) [built-in F_P, eq 18–19]: naive joint position "
            "limit: reach the limit in at most one step\n"
            "    u[0] <= (q_max[0] - q[0]) / dt\n"
            "case.yaml:7:5: control F_P(j1, lower) [built-in F_P, eq 18–19]: naive joint position "
            "limit: reach the limit in at most one step\n"
            "    u[0] >= (q_min[0] - q[0]) / dt\n");
}

// The property over every built-in (the prelude is the factory): at random e-states and
// controls, the lowered row a·u − b equals the direct tree-walk of lhs − rhs.
TEST(EveryBuiltin, LoweringEqualsDirectEvaluation) {
  const int n = 3;
  const EStateSchema schema = PaperSchema(n, 0.004);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> uq(-1.3, 1.3), uqd(-2.0, 2.0), uqdd(-3.0, 3.0),
      ud(-0.05, 0.4), uj(-1.0, 1.0);
  for (const Builtin& b : Builtins()) {
    if (!b.unavailable.empty()) continue;
    const ConstraintSet set = CompileOne(schema, std::string(b.name));
    ControlRows<double> rows = MakeControlRows<double>(set);
    EStateValues<double> values = MakeEStateValues<double>(set);
    for (int trial = 0; trial < 300; ++trial) {
      State s;
      for (int i = 0; i < n; ++i) {
        s.q.push_back(uq(rng));
        s.qd.push_back(uqd(rng));
        s.qdd.push_back(uqdd(rng));
      }
      for (int p = 0; p < schema.num_pairs(); ++p) s.distance.push_back(ud(rng));
      for (int k = 0; k < schema.num_pairs() * n; ++k) s.jab.push_back(uj(rng));
      std::vector<double> u;
      for (int i = 0; i < n; ++i) u.push_back(uqd(rng));
      if (b.kind == ConstraintKind::kControl) {
        LowerControlConstraints(set, s.View(), &rows);
        for (int r = 0; r < set.num_rows(); ++r) {
          const auto direct = set.EvaluateRowDirect(r, s.View(), u);
          ASSERT_EQ(direct.active, rows.active[static_cast<size_t>(r)] == Truth::kTrue) << b.name;
          if (!direct.active) continue;
          double lowered = -rows.b[static_cast<size_t>(r)];
          for (int i = 0; i < n; ++i)
            lowered += rows.a[static_cast<size_t>(r * n + i)] * u[static_cast<size_t>(i)];
          EXPECT_NEAR(lowered, direct.residual, 1e-9 * (1.0 + std::abs(direct.residual)))
              << set.rows()[static_cast<size_t>(r)].label;
        }
      } else {
        EvaluateEStateConstraints(set, s.View(), &values);
        for (int r = 0; r < set.num_checks(); ++r) {
          const auto direct = set.EvaluateCheckDirect(r, s.View());
          EXPECT_NEAR(values.value[static_cast<size_t>(r)], direct.residual, 1e-12) << b.name;
          EXPECT_EQ(values.satisfied[static_cast<size_t>(r)] == Truth::kTrue,
                    direct.residual <= 0.0);
        }
      }
    }
  }
}

}  // namespace
}  // namespace ccert::constraints
