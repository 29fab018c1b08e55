#include "reachability/obstacle_validity.h"

#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/continuous_collision.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "constraints/case_file.h"
#include "constraints/robot_evaluator.h"
#include "tests/reachability/bundled_case.h"

namespace ccert::reachability {
namespace {

// One revolute joint about x at the origin; its link is a capsule along y from y = 0.1 to
// y = 0.5 (centre 0.3, ℓ = 0.2, radius 0.05); the floor z ≤ −0.06 lies 0.01 m below it at
// q = 0. ±1 rad, ±1.5 rad/s, ±2 rad/s², δt = 0.01 s, e_c = 0.003 m.
std::string SingleLinkCase(const std::string& execution) {
  return R"yaml(ccert: 1
name: single_link
robot:
  chain:
    name: one_link
    joints:
      - name: j1
        link: l1
        type: revolute
        axis: [1, 0, 0]
        collisions:
          - shape: capsule
            radius: 0.05
            length: 0.4
            origin: {xyz: [0, 0.3, 0], rpy: [-1.5707963267948966, 0, 0]}
control:
  level: velocity
  dt: 0.01
  execution: )yaml" +
         execution + R"yaml(
limits:
  position: {min: -1, max: 1}
  velocity: 1.5
  acceleration: 2
environment:
  obstacles:
    - name: floor
      shape: half_space
      normal: [0, 0, 1]
      offset: -0.06
  envelopes: {joint: 0.1, cartesian: 0.003}
estate_constraints:
  - builtin: f_P
  - builtin: f_O
control_constraints:
  - builtin: F_V
  - builtin: F_A
  - builtin: F_O
initial:
  q: [0.5]
asb: none
)yaml";
}

constraints::Case Load(const std::string& text) {
  auto loaded = constraints::LoadCaseString(text, "single_link.yaml");
  EXPECT_TRUE(loaded.ok()) << loaded.diagnostics.Format();
  return std::move(*loaded.value);
}

ObstacleValidityOptions FewSamples() {
  ObstacleValidityOptions o;
  o.samples = 8;
  o.adversarial_steps = 2;
  return o;
}

// Closed form, single link. The bound is E(δt) = 2ℓ Ω δt + ½ A δt² with Ω = 1.5 rad/s (one
// joint, axis ⊥ capsule) and A = V² · 0.3 m (centre 0.3 m from the axis) = 0.675 m/s²:
// 0.4 · 1.5 · 0.01 + 0.5 · 0.675 · 1e-4 = 0.006 + 3.375e-5 = 0.00603375 m.
TEST(ObstacleValidity, BoundsASingleTippingCapsuleInClosedForm) {
  const constraints::Case c = Load(SingleLinkCase("exact"));
  const ObstacleValidity v = AnalyseObstacleValidity(c, FewSamples());
  ASSERT_EQ(v.pairs.size(), 1u);
  const PairValidity& p = v.pairs[0];
  EXPECT_EQ(p.row_label, "F_O(l1, floor)");
  EXPECT_NEAR(p.error_bound_m, 0.00603375, 1e-12);
  EXPECT_NEAR(p.required_envelope_m, 0.00603375, 1e-12);
  // e_c = 0.003: 0.6 δt + 0.3375 δt² = 0.003 ⇒ δt = (−0.6 + √(0.36 + 0.00405)) / 0.675
  // = 0.00498653… s.
  EXPECT_NEAR(p.largest_dt_s, (-0.6 + std::sqrt(0.36405)) / 0.675, 1e-9);
  EXPECT_TRUE(v.complete) << v.reason_if_not;
  EXPECT_LE(p.observed_worst_m, p.error_bound_m);
}

// The worst motion in closed form: at q = β = 1e-4 the near end (y = 0.1) is lowest, d =
// 0.01 + 0.1 sin β, J_AB = −0.1 cos β (approach speed of that end for q̇ > 0 is −0.1 q̇).
// With u = −1.5 the link tips through flat and the far end (y = 0.5) comes down:
// D(δt) = 0.01 + 0.5 sin(β − 0.015), prediction d − J_AB u δt = d − 0.0015 cos β, so the
// error is 0.1 sin β − 0.0015 cos β − 0.5 sin(β − 0.015) = 0.0059597… m: 98.8 % of the bound.
TEST(ObstacleValidity, ASingleLinkTippingThroughFlatComesWithinTwoPercentOfTheBound) {
  const constraints::Case c = Load(SingleLinkCase("zoh_velocity"));
  const ObstacleValidity v = AnalyseObstacleValidity(c, FewSamples());
  ASSERT_EQ(v.pairs.size(), 1u);
  auto evaluator = constraints::RobotEvaluator::Create(c);
  ASSERT_TRUE(evaluator.ok());
  const double beta = 1e-4, u = -1.5, dt = 0.01;
  constraints::RobotState s{{beta}, {0.0}, {0.0}};
  ASSERT_TRUE(evaluator.value->Evaluate(s));
  const double d0 = evaluator.value->distance(0);
  const double jab = evaluator.value->jab(0)[0];
  EXPECT_NEAR(d0, 0.01 + 0.1 * std::sin(beta), 1e-12);
  EXPECT_NEAR(jab, -0.1 * std::cos(beta), 1e-12);
  double worst = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const double t = dt * k / 100;
    constraints::RobotState st{{beta + u * t}, {u}, {0.0}};
    ASSERT_TRUE(evaluator.value->Evaluate(st));
    worst = std::max(worst, d0 - jab * u * t - evaluator.value->distance(0));
  }
  const double closed =
      0.1 * std::sin(beta) - 0.0015 * std::cos(beta) - 0.5 * std::sin(beta - 0.015);
  EXPECT_NEAR(worst, closed, 1e-12);
  EXPECT_LE(worst, v.pairs[0].error_bound_m);
  EXPECT_GE(worst, 0.98 * v.pairs[0].error_bound_m);
}

// linear_ramp adds V_Δ δt / 2: |u − q̇| ≤ 2 · 0.01 = 0.02 rad/s (both F_A rows), lever of
// any point ≤ 0.3 + 0.25 = 0.55 m, so 0.55 · 0.02 · 0.01 / 2 = 5.5e-5 m.
TEST(ObstacleValidity, TheLinearRampAddsTheVelocityLagOfHalfAPeriod) {
  const constraints::Case c = Load(SingleLinkCase("linear_ramp"));
  const ObstacleValidity v = AnalyseObstacleValidity(c, FewSamples());
  ASSERT_EQ(v.pairs.size(), 1u);
  EXPECT_NEAR(v.pairs[0].required_envelope_m, 0.00603375 + 5.5e-5, 1e-12);
}

// Random admissible motions of a case: instant-safe q (every pair d ≥ 0) in the joint limits,
// u in the velocity box scaled down until every F_O row J_AB u ≤ d/δt holds, q̇ within the F_A
// band of u. Dense simulation (100 substeps): the linearisation error of every pair and the
// intrusion −D(t) below the row's promise (F_O: 0) must stay under the analysis' bounds.
struct DenseResult {
  double worst_error_ratio = 0.0;      // max over pairs and samples of error / error_bound
  double worst_intrusion_ratio = 0.0;  // max of −D(t) / required_envelope
  int checked = 0;
};

DenseResult DenseSimulation(const constraints::Case& c, const ObstacleValidity& v, int samples,
                            unsigned seed) {
  DenseResult out;
  auto evaluator = constraints::RobotEvaluator::Create(c);
  EXPECT_TRUE(evaluator.ok());
  constraints::RobotEvaluator& ev = *evaluator.value;
  const int n = ev.num_joints(), pairs = ev.num_pairs();
  const double dt = c.control.dt;
  const bool ramp = c.control.execution == constraints::ExecutionModel::kLinearRamp;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> bound(static_cast<size_t>(pairs), 0.0), required = bound;
  for (size_t i = 0; i < v.pairs.size(); ++i) {
    const int p = c.schema.FindPair(v.pairs[i].link, v.pairs[i].obstacle);
    bound[static_cast<size_t>(p)] =
        std::max(bound[static_cast<size_t>(p)], v.pairs[i].error_bound_m);
    required[static_cast<size_t>(p)] = v.pairs[i].required_envelope_m;
  }
  for (int s = 0; s < samples; ++s) {
    constraints::RobotState st;
    st.q.resize(static_cast<size_t>(n));
    st.qd.assign(static_cast<size_t>(n), 0.0);
    st.qdd.assign(static_cast<size_t>(n), 0.0);
    std::vector<double> u(static_cast<size_t>(n));
    for (int j = 0; j < n; ++j) {
      const auto& lim = c.schema.joint_limits[static_cast<size_t>(j)];
      st.q[static_cast<size_t>(j)] = lim.q_min + (lim.q_max - lim.q_min) * unit(rng);
      u[static_cast<size_t>(j)] = (unit(rng) < 0.5 ? lim.qd_min : lim.qd_max) * unit(rng);
    }
    if (!ev.Evaluate(st)) continue;
    std::vector<double> d0(static_cast<size_t>(pairs)), jab(static_cast<size_t>(pairs * n));
    bool safe = true;
    double scale = 1.0;
    for (int p = 0; p < pairs; ++p) {
      d0[static_cast<size_t>(p)] = ev.distance(p);
      safe = safe && d0[static_cast<size_t>(p)] >= 0.0;
      double approach = 0.0;
      for (int j = 0; j < n; ++j) {
        jab[static_cast<size_t>(p * n + j)] = ev.jab(p)[static_cast<size_t>(j)];
        approach += ev.jab(p)[static_cast<size_t>(j)] * u[static_cast<size_t>(j)];
      }
      if (approach > d0[static_cast<size_t>(p)] / dt)
        scale = std::min(scale, d0[static_cast<size_t>(p)] / dt / approach);
    }
    if (!safe) continue;
    for (int j = 0; j < n; ++j) {
      u[static_cast<size_t>(j)] *= scale;
      const auto& lim = c.schema.joint_limits[static_cast<size_t>(j)];
      const double band = lim.qdd_max * dt;
      st.qd[static_cast<size_t>(j)] = std::clamp(
          u[static_cast<size_t>(j)] + band * (2 * unit(rng) - 1), lim.qd_min, lim.qd_max);
    }
    ++out.checked;
    const std::vector<double> q0 = st.q, qd0 = st.qd;
    for (int k = 1; k <= 100; ++k) {
      const double t = dt * k / 100;
      std::vector<double> dq(static_cast<size_t>(n));
      for (int j = 0; j < n; ++j) {
        const size_t jj = static_cast<size_t>(j);
        dq[jj] = ramp ? qd0[jj] * t + (u[jj] - qd0[jj]) * t * t / (2 * dt) : u[jj] * t;
        st.q[jj] = q0[jj] + dq[jj];
      }
      if (!ev.Evaluate(st)) continue;
      for (int p = 0; p < pairs; ++p) {
        const size_t pp = static_cast<size_t>(p);
        if (bound[pp] <= 0.0) continue;
        double predicted = d0[pp];
        for (int j = 0; j < n; ++j) predicted -= jab[pp * n + j] * dq[static_cast<size_t>(j)];
        const double err = predicted - ev.distance(p);
        out.worst_error_ratio = std::max(out.worst_error_ratio, err / bound[pp]);
        out.worst_intrusion_ratio =
            std::max(out.worst_intrusion_ratio, -ev.distance(p) / required[pp]);
      }
    }
  }
  return out;
}

TEST(ObstacleValidity, RandomMotionsOfTheSingleLinkStayWithinTheBound) {
  for (const char* execution : {"exact", "linear_ramp"}) {
    const constraints::Case c = Load(SingleLinkCase(execution));
    const ObstacleValidity v = AnalyseObstacleValidity(c, FewSamples());
    const DenseResult r = DenseSimulation(c, v, 300, 7);
    EXPECT_GT(r.checked, 100) << execution;
    EXPECT_LE(r.worst_error_ratio, 1.0) << execution;
    EXPECT_LE(r.worst_intrusion_ratio, 1.0) << execution;
  }
}

}  // namespace
}  // namespace ccert::reachability

namespace ccert::reachability {
namespace {

constraints::Case Experiment2(double dt) {
  const std::string path = std::string(CCERT_SOURCE_DIR) + "/cases/07_experiment_2.yaml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string from = "dt: 0.002";
  const size_t at = yaml.find(from);
  EXPECT_NE(at, std::string::npos);
  std::ostringstream to;
  to << "dt: " << dt;
  yaml.replace(at, from.size(), to.str());
  auto loaded = constraints::LoadCaseString(yaml, path);
  EXPECT_TRUE(loaded.ok()) << loaded.diagnostics.Format();
  return std::move(*loaded.value);
}

ObstacleValidityOptions ArmOptions() {
  ObstacleValidityOptions o;
  o.samples = 12;
  o.adversarial_steps = 2;
  return o;
}

const PairValidity& Find(const ObstacleValidity& v, const std::string& label) {
  for (const PairValidity& p : v.pairs)
    if (p.row_label == label) return p;
  ADD_FAILURE() << "no row " << label;
  return v.pairs.front();
}

// body3 (capsule ℓ = 0.15 m) is moved by joints 1–3. Its axis e lies in the plane ⊥ to the
// (parallel) axes of joints 2 and 3, so |ω × e|² = (u2 + u3)² + u1² cos²(q2 + q3) ≤ 9 + 2.25:
// Ω⊥ = √11.25 = 3.3541 rad/s, reached at q2 + q3 = 0 inside the limits. A_c: the centre is
// 0.15, 0.6, 0.9 m from joints 3, 2, 1 (offsets summed), so A = 2.25 · (0.9 + 2·0.6 + 2·0.15
// + 0.6 + 2·0.15 + 0.15) = 7.7625 m/s². At δt = 2 ms: 0.3 · 3.3541 · 0.002 + 0.5 · 7.7625 ·
// 4e-6 = 2.0280e-3 m. The branch and bound may only overshoot Ω⊥ (by its tolerance and box
// budget), never undershoot it.
TEST(ObstacleValidity, TheArmsForearmBoundIsItsClosedForm) {
  const constraints::Case c = Experiment2(0.002);
  const ObstacleValidity v = AnalyseObstacleValidity(c, ArmOptions());
  const double exact = 0.3 * std::sqrt(11.25) * 0.002 + 0.5 * 7.7625 * 4e-6;
  for (const char* label : {"F_O(body3, wheel)", "F_O(body3, frame)"}) {
    const PairValidity& p = Find(v, label);
    EXPECT_GE(p.error_bound_m, exact) << label;
    EXPECT_LE(p.error_bound_m, 1.02 * exact) << label;
  }
}

// Experiment 2 (6 joints, 12 pairs) at 500 Hz and 1 kHz: the envelope is recommended, it
// halves with δt (the tipping term is first order), every observed error is below its bound,
// and a dense simulation (100 substeps) of random admissible motions never goes below what
// the row promises by more than the recommended envelope.
TEST(ObstacleValidity, Experiment2RandomAdmissibleMotionsNeverExceedTheEnvelope) {
  double required_500hz = 0.0;
  for (double dt : {0.002, 0.001}) {
    const constraints::Case c = Experiment2(dt);
    const ObstacleValidity v = AnalyseObstacleValidity(c, ArmOptions());
    EXPECT_TRUE(v.complete) << v.reason_if_not;
    EXPECT_EQ(v.pairs.size(), 12u);
    EXPECT_GT(v.required_envelope_m, 0.0);
    EXPECT_LT(v.required_envelope_m, c.envelopes.cartesian) << dt;
    EXPECT_GT(v.largest_dt_s, dt);
    if (dt == 0.002) {
      required_500hz = v.required_envelope_m;
    } else {
      EXPECT_NEAR(v.required_envelope_m, required_500hz / 2, 0.02 * required_500hz);
    }
    double observed = 0.0;
    for (const PairValidity& p : v.pairs) {
      EXPECT_LE(p.observed_worst_m, p.error_bound_m) << p.row_label;
      observed = std::max(observed, p.observed_worst_m);
    }
    // How tight the envelope is on this arm: the line scans find tipping motions of body5
    // (a capsule crossing parallel to the wheel or the frame) at 34–57 % of the bound
    // (random states alone found 1 %). Not the 90 % of the single link: the bound takes the
    // largest angular speed ⊥ the element in any direction, and the obstacles' normals let
    // only part of it tip the element toward them (analysed in the issue's note).
    EXPECT_GE(observed, 0.25 * v.required_envelope_m) << dt;
    const DenseResult r = DenseSimulation(c, v, 60, 11);
    EXPECT_GT(r.checked, 30);
    EXPECT_LE(r.worst_error_ratio, 1.0) << dt;
    EXPECT_LE(r.worst_intrusion_ratio, 1.0) << dt;
  }
}

// The same arm under linear_ramp: q̇ ramps from q̇(k) to u, |u − q̇| ≤ 1 rad/s² · δt (F_A). The
// envelope grows by V_Δ δt / 2 only (a few µm at 500 Hz), and the dense simulation of ramped
// motions stays within it.
TEST(ObstacleValidity, Experiment2UnderALinearRampStaysWithinItsEnvelope) {
  constraints::Case exact = Experiment2(0.002);
  constraints::Case c = Experiment2(0.002);
  c.control.execution = constraints::ExecutionModel::kLinearRamp;
  const ObstacleValidity v = AnalyseObstacleValidity(c, ArmOptions());
  const ObstacleValidity w = AnalyseObstacleValidity(exact, ArmOptions());
  EXPECT_GT(v.required_envelope_m, w.required_envelope_m);
  EXPECT_LT(v.required_envelope_m, w.required_envelope_m + 2e-5);
  const DenseResult r = DenseSimulation(c, v, 40, 13);
  EXPECT_GT(r.checked, 20);
  EXPECT_LE(r.worst_error_ratio, 1.0);
  EXPECT_LE(r.worst_intrusion_ratio, 1.0);
}

// Experiment 3 (joints 2, 3, 5 above the plane z = 0.25 m): a flat obstacle lets a capsule
// lie parallel to it and tip, the motion the bound is built on, so the default sampling and
// adversarial search come within 10 % of the recommended envelope (measured: 95.6 %, body3)
// and never exceed any pair's bound; F_C (a δt = 2e-4 m ≤ d_i − d_s = 0.08 m) needs no more
// than F_O.
TEST(ObstacleValidity, Experiment3AboveAPlaneComesWithinTenPercentOfTheEnvelope) {
  const constraints::Case c = testing::LoadBundledCase("08_experiment_3.yaml");
  const ObstacleValidity v = AnalyseObstacleValidity(c);
  EXPECT_TRUE(v.complete) << v.reason_if_not;
  double observed = 0.0;
  for (const PairValidity& p : v.pairs) {
    EXPECT_LE(p.observed_worst_m, p.error_bound_m) << p.row_label;
    observed = std::max(observed, p.observed_worst_m);
  }
  EXPECT_GE(observed, 0.9 * v.required_envelope_m);
  EXPECT_LE(observed, v.required_envelope_m);
  EXPECT_DOUBLE_EQ(Find(v, "F_C(body3, table)").required_envelope_m,
                   Find(v, "F_O(body3, table)").required_envelope_m);
  const DenseResult r = DenseSimulation(c, v, 60, 5);
  EXPECT_LE(r.worst_error_ratio, 1.0);
  EXPECT_LE(r.worst_intrusion_ratio, 1.0);
}

// A box link on one prismatic joint along x, in front of a wall whose face is at x = 1 m
// (δt = 0.01 s, ±1.5 m/s). Pure translation: Ω = 0 and every second derivative of the
// centre vanishes, so the bound is 0 (the distance between convex bodies is convex along a
// translation, so the linearisation never overestimates it). Confirmed with FCL continuous
// collision, CCDM_TRANS with conservative advancement (exact for translation, DESIGN.md §7),
// between q(k) and q(k+1): at the largest control F_O admits (u = d/δt) scaled by 0.999 the
// sweep is free, while 1.02 d/δt collides (the check can fail).
TEST(ObstacleValidity, ATranslatingLinkHasNoLinearisationErrorAsFclContinuousCollisionConfirms) {
  const constraints::Case c = Load(R"yaml(ccert: 1
name: slider
robot:
  chain:
    name: slider
    joints:
      - name: x
        link: cart
        type: prismatic
        axis: [1, 0, 0]
        collisions:
          - shape: box
            size: [0.2, 0.2, 0.2]
control:
  level: velocity
  dt: 0.01
  execution: zoh_velocity
limits:
  position: {min: -1, max: 1}
  velocity: 1.5
  acceleration: 2
environment:
  obstacles:
    - name: wall
      shape: box
      size: [0.2, 1.0, 1.0]
      pose: {xyz: [1.1, 0, 0]}
estate_constraints:
  - builtin: f_O
control_constraints:
  - builtin: F_V
  - builtin: F_O
initial:
  q: [0]
asb: none
)yaml");
  const ObstacleValidity v = AnalyseObstacleValidity(c, FewSamples());
  ASSERT_EQ(v.pairs.size(), 1u);
  EXPECT_EQ(v.pairs[0].error_bound_m, 0.0);
  EXPECT_EQ(v.pairs[0].required_envelope_m, 0.0);
  EXPECT_EQ(v.pairs[0].largest_dt_s, std::numeric_limits<double>::infinity());

  auto evaluator = constraints::RobotEvaluator::Create(c);
  ASSERT_TRUE(evaluator.ok());
  const auto link = std::make_shared<fcl::Boxd>(0.2, 0.2, 0.2);
  const auto wall = std::make_shared<fcl::Boxd>(0.2, 1.0, 1.0);
  fcl::Transform3d wall_pose = fcl::Transform3d::Identity();
  wall_pose.translation() << 1.1, 0, 0;
  const fcl::ContinuousCollisionRequestd request(100, 1e-6, fcl::CCDM_TRANS, fcl::GST_LIBCCD,
                                                 fcl::CCDC_CONSERVATIVE_ADVANCEMENT);
  auto sweep_collides = [&](double q0, double u) {
    fcl::Transform3d begin = fcl::Transform3d::Identity(), end = begin;
    begin.translation() << q0, 0, 0;
    end.translation() << q0 + u * 0.01, 0, 0;
    fcl::ContinuousCollisionResultd result;
    fcl::continuousCollide(link.get(), begin, end, wall.get(), wall_pose, wall_pose, request,
                           result);
    return result.is_collide;
  };
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int binding = 0;
  for (int s = 0; s < 50; ++s) {
    const double q0 = 0.8 + 0.099 * unit(rng);  // d in (0.001, 0.1) m
    constraints::RobotState st{{q0}, {0.0}, {0.0}};
    ASSERT_TRUE(evaluator.value->Evaluate(st));
    const double d = evaluator.value->distance(0), jab = evaluator.value->jab(0)[0];
    EXPECT_NEAR(d, 0.9 - q0, 1e-9);
    EXPECT_NEAR(jab, 1.0, 1e-9);
    const double u_max = d / 0.01 / jab;  // F_O: J_AB u <= d / δt
    if (u_max > 1.5) continue;
    ++binding;
    EXPECT_FALSE(sweep_collides(q0, 0.999 * u_max)) << q0;
    EXPECT_TRUE(sweep_collides(q0, 1.02 * u_max)) << q0;
  }
  EXPECT_GT(binding, 3);
}

}  // namespace
}  // namespace ccert::reachability
