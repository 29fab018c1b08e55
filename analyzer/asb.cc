#include "analyzer/asb.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "constraints/robot_evaluator.h"
#include "controller/braking.h"
#include "controller/online_controller.h"
#include "model/geometry.h"

namespace ccert::analyzer {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Number(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string Short(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

// What the derivation found: everything Run reports and Verify compares.
struct Derivation {
  std::string failed;  // the first property that fails, in a sentence; empty when verified
  std::string body;    // certificate lines (deterministic)
  std::vector<Metric> metrics;
  std::vector<std::string> warnings;
  int stop_steps = 0;  // N
};

// A zero task on the last active joint's child link: the controller needs one to be built,
// and the ASB does not depend on it.
constraints::TaskSpec AnyTask(const constraints::Case& c) {
  if (c.task) return *c.task;
  constraints::TaskSpec task;
  const model::RobotModel& robot = c.robot;
  const int joint = robot.active_joints().back();
  task.link_index = robot.joints()[static_cast<size_t>(joint)].child_link;
  task.link = robot.links()[static_cast<size_t>(task.link_index)].name;
  constraints::TaskSegment still;
  still.until = 1.0;
  task.segments.push_back(still);
  return task;
}

// Property 2 for one factor: the braking profile from ±q̇_M of every joint. Returns the stop
// index N (−1 with `failed` set when a step breaks f_V or f_A or the profile does not stop).
int CheckProfile(const constraints::Case& c, double factor, const char* which,
                 std::vector<double>* distance, std::string* failed) {
  const constraints::EStateSchema& s = c.schema;
  const int n = s.num_joints();
  const double dt = c.control.dt;
  std::vector<double> e_down(static_cast<size_t>(n)), e_up(static_cast<size_t>(n));
  std::vector<double> q0(static_cast<size_t>(n), 0.0);
  for (size_t j = 0; j < static_cast<size_t>(n); ++j) {
    e_down[j] = factor * std::fabs(s.joint_limits[j].qdd_min) * dt;
    e_up[j] = factor * s.joint_limits[j].qdd_max * dt;
  }
  distance->assign(static_cast<size_t>(n), 0.0);
  int stop = 0;
  controller::BrakingProfile profile(n);
  for (const bool upward : {true, false}) {
    std::vector<double> v0(static_cast<size_t>(n));
    for (size_t j = 0; j < static_cast<size_t>(n); ++j)
      v0[j] = upward ? s.joint_limits[j].qd_max : s.joint_limits[j].qd_min;
    profile.Reset(q0, v0, e_down, e_up, dt, c.control.execution);
    constexpr int kMaxSteps = 10'000'000;
    if (profile.StopIndex() > kMaxSteps) {
      *failed = std::string(which) + " takes " + std::to_string(profile.StopIndex()) +
                " steps to stop (more than " + std::to_string(kMaxSteps) + ")";
      return -1;
    }
    stop = std::max(stop, profile.StopIndex());
    for (int j = 0; j < n; ++j) {
      const auto& limits = s.joint_limits[static_cast<size_t>(j)];
      const double a_max = std::max(std::fabs(limits.qdd_min), limits.qdd_max);
      const double v_max = std::max(std::fabs(limits.qd_min), limits.qd_max);
      for (int i = 0; i < profile.StopIndex(j); ++i) {
        const double v = profile.Velocity(j, i), next = profile.Velocity(j, i + 1);
        const double qdd = (next - v) / dt;
        const bool within_a =
            qdd >= limits.qdd_min * (1 + 1e-12) && qdd <= limits.qdd_max * (1 + 1e-12);
        const bool slower = std::fabs(next) <= std::fabs(v) && std::fabs(next) <= v_max;
        if (!within_a || !slower) {
          *failed = std::string(which) + " of joint '" + s.joint_names[static_cast<size_t>(j)] +
                    "' from " + Short(v0[static_cast<size_t>(j)]) + " rad/s: step " +
                    std::to_string(i) + " goes from " + Short(v) + " to " + Short(next) +
                    " rad/s (acceleration " + Short(qdd) + " rad/s², limit " + Short(a_max) + ")";
          return -1;
        }
      }
      if (profile.Velocity(j, profile.StopIndex(j)) != 0.0) {
        *failed = std::string(which) + " of joint '" + s.joint_names[static_cast<size_t>(j)] +
                  "' does not reach rest at its stop index";
        return -1;
      }
      const double d = std::fabs(profile.Position(j, profile.StopIndex(j)));
      (*distance)[static_cast<size_t>(j)] = std::max((*distance)[static_cast<size_t>(j)], d);
    }
  }
  return stop;
}

Derivation Derive(const constraints::Case& c) {
  Derivation d;
  const constraints::EStateSchema& s = c.schema;
  const double factor = c.asb.prediction_factor;
  d.body = "asb " + std::string(constraints::AsbKindName(c.asb.kind)) + " prediction_factor " +
           Number(factor) +
           (c.asb.kind == constraints::AsbKind::kMixable ? " alpha " + Number(c.asb.alpha) : "") +
           " execution " + constraints::ExecutionModelName(c.control.execution) + "\n";
  // 1. The controller accepts the case.
  for (int j = 0; j < s.num_joints(); ++j) {
    const auto& l = s.joint_limits[static_cast<size_t>(j)];
    if (!std::isfinite(l.qd_min) || !std::isfinite(l.qd_max) || !std::isfinite(l.qdd_min) ||
        !std::isfinite(l.qdd_max)) {
      d.failed = "joint '" + s.joint_names[static_cast<size_t>(j)] +
                 "' lacks a velocity or acceleration limit: the braking ASB needs both";
      return d;
    }
  }
  for (int j = 0; j < s.num_joints(); ++j) {
    const auto& l = s.joint_limits[static_cast<size_t>(j)];
    if (!l.has_jerk) continue;
    const double jump = (l.qdd_max - l.qdd_min) / c.control.dt;
    d.failed = "the case limits the jerk of joint '" + s.joint_names[static_cast<size_t>(j)] +
               "' (" + Short(std::max(-l.qddd_min, l.qddd_max)) +
               " rad/s³), which full joint deceleration does not respect: braking can change "
               "q̈ by up to q̈_M − q̈_m in one period (a jerk of " +
               Short(jump) + " rad/s³)";
    return d;
  }
  try {
    const controller::OnlineController accepted(c, AnyTask(c), {});
    (void)accepted;
  } catch (const std::exception& e) {
    d.failed = std::string("the reference controller does not accept the case: ") + e.what();
    return d;
  }
  // 2. The braking profiles.
  std::vector<double> distance, distance2;
  const int stop = CheckProfile(c, factor, "ASB1 braking", &distance, &d.failed);
  if (stop < 0) return d;
  if (c.asb.kind == constraints::AsbKind::kMixable) {
    if (CheckProfile(c, factor * c.asb.alpha, "ASB2 braking", &distance2, &d.failed) < 0) return d;
  }
  d.stop_steps = stop;
  for (int j = 0; j < s.num_joints(); ++j)
    d.body += "joint " + s.joint_names[static_cast<size_t>(j)] + " braking_distance " +
              Number(distance[static_cast<size_t>(j)]) + "\n";
  d.body += "stop_steps " + std::to_string(stop) + "\n";
  // 3. The initial state: static and ASB-safe.
  const constraints::InitialSet& init = c.initial;
  if (!init.IsPoint() || init.qd_max.cwiseAbs().maxCoeff() != 0.0 ||
      init.qdd_max.cwiseAbs().maxCoeff() != 0.0) {
    d.failed =
        "the initial set is not one static state (q̇ = 0, q̈ = 0): Algorithm 1 starts from "
        "a checked static state, and ccert checks one";
    return d;
  }
  model::LoadResult<constraints::RobotEvaluator> evaluator = constraints::RobotEvaluator::Create(c);
  if (!evaluator.ok()) {
    d.failed = "the scene cannot be built: " + evaluator.diagnostics.Format();
    return d;
  }
  constraints::RobotState start;
  for (Eigen::Index j = 0; j < init.q_min.size(); ++j) {
    start.q.push_back(init.q_min[j]);
    start.qd.push_back(0.0);
    start.qdd.push_back(0.0);
  }
  if (!evaluator.value->Evaluate(start) || !constraints::InstantSafe(evaluator.value->checks())) {
    d.failed = "the initial state is not instant-safe";
    return d;
  }
  bool fcl = false;
  double min_distance = kInf;
  for (int p = 0; p < evaluator.value->num_pairs(); ++p) {
    const double distance_p = evaluator.value->distance(p);
    min_distance = std::min(min_distance, distance_p);
    fcl = fcl || !evaluator.value->DistanceIsAnalytic(p);
    if (distance_p < c.envelopes.cartesian) {
      d.failed = "the initial state is closer than e_c = " + Short(c.envelopes.cartesian) +
                 " m to an obstacle: " + evaluator.value->PairLabel(p) + " at " +
                 Short(distance_p) + " m";
      return d;
    }
  }
  d.body += "initial static asb_safe\n";
  // The sweep of each link during a stop from full speed, and the online cost.
  std::vector<model::Obstacle> obstacles;
  for (const model::CollisionElement& e : c.obstacles) obstacles.push_back({e.name, e});
  model::LoadResult<model::CollisionScene> scene =
      model::CollisionScene::Create(c.robot, std::move(obstacles));
  double sweep = 0.0;
  std::string sweep_link;
  if (scene.ok()) {
    for (const std::string& name : s.link_names) {
      const std::vector<double> arms = controller::LeverArms(*scene.value, c.robot.FindLink(name));
      double link_sweep = 0.0;
      for (size_t j = 0; j < arms.size() && j < distance.size(); ++j)
        if (arms[j] > 0.0) link_sweep += arms[j] * distance[j];
      if (link_sweep > sweep) {
        sweep = link_sweep;
        sweep_link = name;
      }
    }
  }
  const controller::ControllerOptions defaults;
  const int pairs = s.num_pairs();
  d.metrics = {{"stop_steps", static_cast<double>(stop)},
               {"stop_time_s", stop * c.control.dt},
               {"max_braking_distance_rad", *std::max_element(distance.begin(), distance.end())},
               {"pairs", static_cast<double>(pairs)}};
  if (pairs > 0) {
    d.metrics.push_back({"max_sweep_m", sweep});
    d.metrics.push_back({"initial_min_distance_m", min_distance});
    // Online: the rows' evaluation, then at most max_distance_queries evaluations of every
    // pair per ASB check (ASB1, and ASB2 for mixable); a check at every braking state would
    // take stop_steps of them.
    const int checks = c.asb.kind == constraints::AsbKind::kMixable ? 2 : 1;
    d.metrics.push_back(
        {"distance_queries_per_step_max",
         static_cast<double>((1 + checks * defaults.max_distance_queries) * pairs)});
    d.metrics.push_back(
        {"distance_queries_per_step_every_braking_state", static_cast<double>(stop * pairs)});
    if (!sweep_link.empty())
      d.warnings.push_back("a stop from full speed sweeps the link '" + sweep_link +
                           "' by at most " + Short(sweep) +
                           " m (lever arms × braking distances); the online check bounds the "
                           "sweep of the actual trajectory the same way");
  }
  if (fcl)
    d.warnings.push_back(
        "some pairs' distances come from FCL (not analytic): the online check of the braking "
        "trajectory is only as sound as FCL's distances, which are not guaranteed lower bounds");
  d.warnings.push_back(
      "the verification rests on the controller's execution model (" +
      std::string(constraints::ExecutionModelName(c.control.execution)) +
      ") and on its online check of positions and distances along each braking trajectory "
      "before a task control is sent (controller/online_controller.h); a measured state that "
      "differs from the prediction makes the controller re-check braking from that state");
  return d;
}

class AsbAnalysis final : public Analysis {
 public:
  AnalysisKind kind() const override { return AnalysisKind::kAsb; }
  RowClaims Claim(const constraints::Case&) const override { return {}; }

  AnalysisOutcome Run(const constraints::Case& loaded, const AnalysisContext&) const override {
    AnalysisOutcome out;
    out.certificate.kind = kind();
    if (loaded.asb.kind == constraints::AsbKind::kNone) return out;
    const Derivation d = Derive(loaded);
    AnalysisReport r;
    r.kind = kind();
    r.name = std::string("asb(") + constraints::AsbKindName(loaded.asb.kind) + ")";
    r.metrics = d.metrics;
    r.warnings = d.warnings;
    const std::string what = loaded.asb.kind == constraints::AsbKind::kMixable
                                 ? "Algorithm 2: ASB1 full joint deceleration and ASB2 at alpha " +
                                       Short(loaded.asb.alpha) + " of it"
                                 : std::string("Algorithm 1: full joint deceleration");
    if (!d.failed.empty()) {
      r.verdict = Verdict::kInconclusive;
      r.evidence = Evidence::kSampled;
      r.reason = "the configured ASB (" + what + ") is not verified: " + d.failed;
      out.reports.push_back(std::move(r));
      return out;
    }
    r.verdict = Verdict::kCertifiedWithAsb;
    r.evidence = Evidence::kProved;
    r.reason = "the configured ASB (" + what + " at " + Short(loaded.asb.prediction_factor) +
               " of the acceleration limits) is verified: from every state within the velocity "
               "limits it stops within " +
               std::to_string(d.stop_steps) + " steps (" + Short(d.stop_steps * loaded.control.dt) +
               " s) keeping f_V and f_A; the initial state is static and ASB-safe; positions "
               "and distances (≥ e_c) along each trajectory are checked online over the "
               "continuous motion before a task control is sent";
    out.reports.push_back(std::move(r));
    out.certificate.body = d.body;
    return out;
  }

  VerifyOutcome Verify(const constraints::Case& loaded, const CertificateSection& section,
                       const std::string& file) const override {
    VerifyOutcome out;
    // No section: nothing to re-check (an ASB covers no rows, so coverage does not need it).
    if (section.body.empty()) return out;
    if (loaded.asb.kind == constraints::AsbKind::kNone) {
      out.ok = false;
      out.error = file + ":" + std::to_string(section.first_line) +
                  ":1: error: the certificate verifies an ASB, but the case configures none";
      return out;
    }
    const Derivation d = Derive(loaded);
    if (!d.failed.empty() || d.body != section.body) {
      out.ok = false;
      out.lines.push_back("  asb: the section does not match what the case gives" +
                          (d.failed.empty() ? std::string() : ": " + d.failed));
      return out;
    }
    out.lines.push_back("  asb(" + std::string(constraints::AsbKindName(loaded.asb.kind)) +
                        "): re-derived (stops within " + std::to_string(d.stop_steps) +
                        " steps, initial state static and ASB-safe)");
    return out;
  }
};

}  // namespace

std::unique_ptr<Analysis> MakeAsbAnalysis() { return std::make_unique<AsbAnalysis>(); }

}  // namespace ccert::analyzer
