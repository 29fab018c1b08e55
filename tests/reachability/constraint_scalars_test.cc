// The property over every built-in, for the set-valued and the differentiating scalar:
// interval lowering encloses double lowering at random points of random boxes, and the
// ceres::Jet derivatives of a(σ), b(σ) match central finite differences.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "constraints/constraint_set.h"
#include "constraints/prelude.h"
#include "reachability/interval.h"

namespace ccert::reachability {
namespace {

using constraints::Builtin;
using constraints::Builtins;
using constraints::ConstraintKind;
using constraints::ConstraintSet;
using constraints::ConstraintSpec;
using constraints::EStateSchema;
using constraints::EStateView;
using constraints::Truth;

constexpr int kJoints = 2;
constexpr int kPairs = 4;
constexpr int kDims = 3 * kJoints + kPairs + kPairs * kJoints;  // q, qd, qdd, d, J_AB
using Jet = ceres::Jet<double, kDims>;

EStateSchema Schema() {
  EStateSchema s;
  for (int i = 0; i < kJoints; ++i) {
    s.joint_names.push_back("j" + std::to_string(i + 1));
    constraints::JointParameters p;
    p.q_min = -1.0, p.q_max = 1.0, p.qd_min = -1.5, p.qd_max = 1.5;
    p.qdd_min = -2.0, p.qdd_max = 2.0, p.qddd_min = -50.0, p.qddd_max = 50.0;
    p.has_position = p.has_velocity = p.has_acceleration = p.has_jerk = true;
    s.joint_limits.push_back(p);
  }
  s.dt = 0.002;
  s.link_names = {"link5", "link6"};
  s.obstacle_names = {"wheel", "wall"};
  for (int l = 0; l < 2; ++l)
    for (int o = 0; o < 2; ++o) s.pairs.push_back({l, o});
  return s;
}

ConstraintSet Compile(const Builtin& b) {
  ConstraintSpec spec;
  spec.builtin = std::string(b.name);
  spec.where = {"case.yaml", 3, 5};
  if (b.name == "F_C") spec.params = {{"a", 0.5}, {"d_s", 0.07}, {"d_i", 0.15}};
  std::vector<ConstraintSpec> control, estate;
  (b.kind == ConstraintKind::kControl ? control : estate).push_back(spec);
  auto result = constraints::CompileConstraints(Schema(), control, estate);
  EXPECT_TRUE(result.ok()) << result.diagnostics.Format();
  return *result.value;
}

// σ as one flat vector x of kDims numbers, split into the view's arrays.
template <typename T>
struct State {
  std::vector<T> q, qd, qdd, d, jab;
  explicit State(const std::vector<T>& x) {
    size_t k = 0;
    for (auto* v : {&q, &qd, &qdd})
      for (int i = 0; i < kJoints; ++i) v->push_back(x[k++]);
    for (int p = 0; p < kPairs; ++p) d.push_back(x[k++]);
    for (int p = 0; p < kPairs * kJoints; ++p) jab.push_back(x[k++]);
  }
  EStateView<T> View() const { return {q, qd, qdd, d, jab}; }
};

std::vector<double> RandomPoint(std::mt19937& rng) {
  std::uniform_real_distribution<double> q(-1.2, 1.2), qd(-2.0, 2.0), qdd(-3.0, 3.0), d(-0.02, 0.3),
      j(-1.0, 1.0);
  std::vector<double> x;
  for (int i = 0; i < kJoints; ++i) x.push_back(q(rng));
  for (int i = 0; i < kJoints; ++i) x.push_back(qd(rng));
  for (int i = 0; i < kJoints; ++i) x.push_back(qdd(rng));
  for (int p = 0; p < kPairs; ++p) x.push_back(d(rng));
  for (int p = 0; p < kPairs * kJoints; ++p) x.push_back(j(rng));
  return x;
}

// Every value of the rows (a then b) and of the e-state checks, in double.
std::vector<double> Values(const ConstraintSet& set, const std::vector<double>& x,
                           std::vector<Truth>* active) {
  const State<double> s(x);
  std::vector<double> out;
  if (set.num_rows() > 0) {
    auto rows = constraints::MakeControlRows<double>(set);
    constraints::LowerControlConstraints(set, s.View(), &rows);
    out = rows.a;
    out.insert(out.end(), rows.b.begin(), rows.b.end());
    *active = rows.active;
  } else {
    auto values = constraints::MakeEStateValues<double>(set);
    constraints::EvaluateEStateConstraints(set, s.View(), &values);
    out = values.value;
    *active = values.active;
  }
  return out;
}

TEST(EveryBuiltin, IntervalLoweringEnclosesDoubleLowering) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const Builtin& b : Builtins()) {
    if (!b.unavailable.empty()) continue;
    const ConstraintSet set = Compile(b);
    int unknown_guards = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const std::vector<double> center = RandomPoint(rng);
      const double radius = std::pow(10.0, -4.0 * unit(rng));  // 1e-4 … 1 relative
      std::vector<Interval> box;
      std::vector<double> lo, hi;
      for (double c : center) {
        const double r = radius * (0.01 + 0.2 * unit(rng));
        lo.push_back(c - r);
        hi.push_back(c + r);
        box.push_back(Interval(c - r, c + r));
      }
      const State<Interval> s(box);
      std::vector<Interval> enclosure;
      std::vector<Truth> box_active;
      if (set.num_rows() > 0) {
        auto rows = constraints::MakeControlRows<Interval>(set);
        constraints::LowerControlConstraints(set, s.View(), &rows);
        enclosure = rows.a;
        enclosure.insert(enclosure.end(), rows.b.begin(), rows.b.end());
        box_active = rows.active;
      } else {
        auto values = constraints::MakeEStateValues<Interval>(set);
        constraints::EvaluateEStateConstraints(set, s.View(), &values);
        enclosure = values.value;
        box_active = values.active;
      }
      for (Truth t : box_active) unknown_guards += t == Truth::kUnknown;
      for (int k = 0; k < 20; ++k) {
        std::vector<double> x;
        for (size_t i = 0; i < lo.size(); ++i) x.push_back(lo[i] + unit(rng) * (hi[i] - lo[i]));
        std::vector<Truth> active;
        const std::vector<double> v = Values(set, x, &active);
        const size_t rows = active.size();
        const size_t a_size = set.num_rows() > 0 ? rows * kJoints : 0;
        for (size_t r = 0; r < rows; ++r) {
          if (box_active[r] != Truth::kUnknown) {
            ASSERT_EQ(box_active[r], active[r]) << b.name;
          }
          if (box_active[r] == Truth::kUnknown && active[r] == Truth::kFalse) continue;
          const size_t b_index = a_size + r;
          ASSERT_TRUE(enclosure[b_index].Contains(v[b_index]))
              << b.name << " row " << r << ": " << enclosure[b_index].ToString() << " misses "
              << v[b_index];
          for (size_t i = 0; i < a_size / std::max<size_t>(rows, 1); ++i) {
            const size_t a_index = r * kJoints + i;
            if (active[r] == Truth::kFalse) continue;
            ASSERT_TRUE(enclosure[a_index].Contains(v[a_index])) << b.name;
          }
        }
      }
    }
    if (b.name == "F_C") {
      EXPECT_GT(unknown_guards, 0) << "the undecided guard was never exercised";
    }
  }
}

TEST(EveryBuiltin, JetDerivativesMatchCentralFiniteDifferences) {
  std::mt19937 rng(5);
  int kinks = 0, compared = 0;
  for (const Builtin& b : Builtins()) {
    if (!b.unavailable.empty()) continue;
    const ConstraintSet set = Compile(b);
    for (int trial = 0; trial < 100; ++trial) {
      const std::vector<double> x = RandomPoint(rng);
      std::vector<Jet> xj;
      for (int i = 0; i < kDims; ++i) xj.push_back(Jet(x[static_cast<size_t>(i)], i));
      const State<Jet> s(xj);
      std::vector<Jet> jets;
      if (set.num_rows() > 0) {
        auto rows = constraints::MakeControlRows<Jet>(set);
        constraints::LowerControlConstraints(set, s.View(), &rows);
        jets = rows.a;
        jets.insert(jets.end(), rows.b.begin(), rows.b.end());
      } else {
        auto values = constraints::MakeEStateValues<Jet>(set);
        constraints::EvaluateEStateConstraints(set, s.View(), &values);
        jets = values.value;
      }
      std::vector<Truth> active;
      const std::vector<double> v = Values(set, x, &active);
      for (int i = 0; i < kDims; ++i) {
        const double h = 1e-6;
        std::vector<double> xp = x, xm = x;
        xp[static_cast<size_t>(i)] += h;
        xm[static_cast<size_t>(i)] -= h;
        std::vector<Truth> ap, am;
        const std::vector<double> vp = Values(set, xp, &ap), vm = Values(set, xm, &am);
        if (ap != active || am != active) continue;  // a guard switches within h
        for (size_t k = 0; k < v.size(); ++k) {
          if (!std::isfinite(v[k])) continue;  // inactive row: b = +∞
          ASSERT_NEAR(jets[k].a, v[k], 1e-12 * (1 + std::abs(v[k])));
          const double fd = (vp[k] - vm[k]) / (2 * h);
          // A kink within h (min, max, abs, the argmin of min_over switching): the one-sided
          // slopes disagree and there is no derivative to compare with.
          const double forward = (vp[k] - v[k]) / h, backward = (v[k] - vm[k]) / h;
          if (std::abs(forward - backward) > 1e-4 * (1 + std::abs(fd))) {
            ++kinks;
            continue;
          }
          ++compared;
          EXPECT_NEAR(jets[k].v[i], fd, 1e-5 * (1 + std::abs(fd)))
              << b.name << " value " << k << " d/dx" << i;
        }
      }
    }
  }
  // Kinks are rare: the comparison covered almost every derivative.
  EXPECT_LT(kinks, compared / 1000);
}

}  // namespace
}  // namespace ccert::reachability
