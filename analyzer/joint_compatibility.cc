#include "analyzer/joint_compatibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "reachability/joint_bmc.h"

namespace ccert::analyzer {
namespace {

using reachability::InductionStatus;

std::string Format(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string Where(const constraints::RowInfo& info) {
  if (info.where.file.empty()) return "";
  return info.where.file + ":" + std::to_string(info.where.line);
}

std::vector<std::string> Labels(const constraints::ConstraintSet& set,
                                const reachability::JointSystem& system) {
  std::vector<std::string> out;
  for (int r : system.rows) out.push_back(set.rows()[static_cast<size_t>(r)].label);
  return out;
}

bool UsesBuiltin(const constraints::ConstraintSet& set, const reachability::JointSystem& system,
                 const std::string& builtin) {
  for (int r : system.rows)
    if (set.rows()[static_cast<size_t>(r)].builtin == builtin) return true;
  return false;
}

WitnessReport ToReport(const constraints::ConstraintSet& set,
                       const reachability::JointSystem& system,
                       const reachability::JointWitness& w) {
  WitnessReport r;
  r.joint = system.joint_name;
  for (const auto& s : w.states) r.states.push_back({s[0], s[1], s[2]});
  r.controls = w.controls;
  for (const auto& ai : w.intervals) r.intervals.push_back({ai.lower, ai.upper});
  if (w.lower_row >= 0) {
    r.lower_constraint = set.rows()[static_cast<size_t>(w.lower_row)].label;
    r.lower_where = Where(set.rows()[static_cast<size_t>(w.lower_row)]);
  }
  if (w.upper_row >= 0) {
    r.upper_constraint = set.rows()[static_cast<size_t>(w.upper_row)].label;
    r.upper_where = Where(set.rows()[static_cast<size_t>(w.upper_row)]);
  }
  r.crossing = w.crossing;
  r.overshoot = w.overshoot;
  r.best_effort_steps = w.best_effort_steps;
  r.strategy = w.strategy;
  r.initial_state_empty = w.controls.empty();
  return r;
}

// The case's control specs with every F_P replaced by `replacement`; empty when F_P is absent.
std::vector<constraints::ConstraintSpec> Reformulate(
    const std::vector<constraints::ConstraintSpec>& specs, const std::string& replacement) {
  std::vector<constraints::ConstraintSpec> out = specs;
  bool changed = false;
  for (auto& s : out) {
    if (s.builtin != "F_P") continue;
    if (s.name == "F_P" || s.name.empty()) s.name = replacement;
    s.builtin = replacement;
    changed = true;
  }
  if (!changed) out.clear();
  return out;
}

struct Reformulated {
  bool compiled = false;
  constraints::ConstraintSet set;
  reachability::JointSystem system;
  reachability::InductionResult induction;
};

Reformulated AnalyseReformulation(const constraints::EStateSchema& schema,
                                  const std::vector<constraints::ConstraintSpec>& control_specs,
                                  const std::vector<constraints::ConstraintSpec>& estate_specs,
                                  const std::string& replacement, int joint,
                                  const reachability::JointInitialBox& initial,
                                  const JointAnalysisOptions& options, bool prove) {
  Reformulated r;
  const auto specs = Reformulate(control_specs, replacement);
  if (specs.empty()) return r;
  auto compiled = constraints::CompileConstraints(schema, specs, estate_specs);
  if (!compiled.ok()) return r;
  r.compiled = true;
  r.set = std::move(*compiled.value);
  r.system = reachability::ExtractJointSystems(r.set, schema).joints[static_cast<size_t>(joint)];
  if (!prove) return r;
  reachability::InductionOptions io;
  io.max_k = options.max_k;
  io.max_boxes = options.max_boxes;
  io.deadline = options.deadline;
  io.keep_tree = false;
  io.cache = options.proof_cache;
  r.induction = reachability::ProveJointCompatibility(r.set, r.system, initial, io);
  return r;
}

// Upper bound of the joint's upper position rows at q [rad/s] (the smallest of the rows that
// read q), for comparing formulations.
double UpperPositionBound(const constraints::ConstraintSet& set,
                          const reachability::JointSystem& system, double q) {
  reachability::JointRowEvaluator<double> rows(set, system);
  const auto& values = rows.Evaluate({q, 0.0, 0.0});
  double best = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < values.size(); ++k) {
    if ((reachability::RowReadDims(set, system.rows[k]) & 1) == 0) continue;
    if (values[k].active == constraints::Truth::kFalse || !(values[k].a > 0.0)) continue;
    best = std::min(best, values[k].b / values[k].a);
  }
  return best;
}

JointInfo InfoOf(const constraints::EStateSchema& schema, const reachability::JointSystem& system) {
  const constraints::JointParameters& lim = schema.joint_limits[static_cast<size_t>(system.joint)];
  JointInfo info;
  info.name = system.joint_name;
  info.dt = system.dt;
  info.lower = {lim.q_min, lim.qd_min, lim.qdd_min, lim.qddd_min};
  info.upper = {lim.q_max, lim.qd_max, lim.qdd_max, lim.qddd_max};
  return info;
}

// The phase plane of the report at q̈ = 0 on a 201 × 401 grid over the position and velocity
// limits; none when either is unbounded.
std::optional<PhasePlane> SamplePhasePlane(const constraints::ConstraintSet& set,
                                           const reachability::JointSystem& system,
                                           const JointInfo& info) {
  constexpr int kPositions = 201, kVelocities = 401;
  for (int d = 0; d < 2; ++d)
    if (!std::isfinite(info.lower[static_cast<size_t>(d)]) ||
        !std::isfinite(info.upper[static_cast<size_t>(d)]) ||
        !(info.lower[static_cast<size_t>(d)] < info.upper[static_cast<size_t>(d)]))
      return std::nullopt;
  reachability::JointRowEvaluator<double> rows(set, system);
  PhasePlane plane;
  const bool acceleration_ok = info.lower[2] <= 0.0 && 0.0 <= info.upper[2];
  for (int i = 0; i < kPositions; ++i) {
    const double q = i + 1 == kPositions
                         ? info.upper[0]
                         : info.lower[0] + (info.upper[0] - info.lower[0]) * i / (kPositions - 1);
    std::optional<std::pair<double, double>> range;
    for (int k = 0; k < kVelocities && acceleration_ok; ++k) {
      const double qd = k + 1 == kVelocities ? info.upper[1]
                                             : info.lower[1] + (info.upper[1] - info.lower[1]) * k /
                                                                   (kVelocities - 1);
      if (reachability::PointAdmissibleInterval(system, rows.Evaluate({q, qd, 0.0})).empty())
        continue;
      if (!range) range = std::pair{qd, qd};
      range->first = std::min(range->first, qd);
      range->second = std::max(range->second, qd);
    }
    plane.q.push_back(q);
    plane.qd_range.push_back(range);
  }
  return plane;
}

}  // namespace

reachability::JointInitialBox InitialBoxOf(const constraints::Case& c, int joint) {
  reachability::JointInitialBox b;
  const auto& in = c.initial;
  auto at = [joint](const Eigen::VectorXd& v) { return joint < v.size() ? v[joint] : 0.0; };
  b.box = {reachability::Interval(at(in.q_min), at(in.q_max)),
           reachability::Interval(at(in.qd_min), at(in.qd_max)),
           reachability::Interval(at(in.qdd_min), at(in.qdd_max))};
  return b;
}

JointAnalysis AnalyzeJoint(const constraints::ConstraintSet& set,
                           const constraints::EStateSchema& schema,
                           const reachability::JointSystem& system,
                           const reachability::JointInitialBox& initial,
                           const std::vector<constraints::ConstraintSpec>& control_specs,
                           const std::vector<constraints::ConstraintSpec>& estate_specs,
                           const JointAnalysisOptions& options) {
  JointAnalysis out;
  AnalysisReport& rep = out.report;
  rep.kind = "joint_compatibility";
  rep.name = "joint_compatibility(" + system.joint_name + ")";
  rep.constraints = Labels(set, system);
  rep.joint = InfoOf(schema, system);
  rep.phase_plane = SamplePhasePlane(set, system, *rep.joint);
  const double dt = system.dt;
  if (system.rows.empty()) {
    rep.verdict = Verdict::kCertified;
    rep.evidence = Evidence::kProved;
    rep.reason = "no control constraint bounds this joint";
    out.proved = true;
    return out;
  }

  // A confirmed witness: the finding, the violation it leads to, and the reformulations.
  auto report_falsified = [&](const reachability::JointWitness& w) {
    out.falsified = true;
    rep.verdict = Verdict::kIncompatible;
    rep.evidence = Evidence::kFalsified;
    rep.witness = ToReport(set, system, w);
    const WitnessReport& wr = *rep.witness;
    rep.metrics.push_back({"witness_steps", static_cast<double>(w.controls.size())});
    rep.metrics.push_back({"crossing_rad_per_s", w.crossing});
    rep.metrics.push_back({"max_overshoot_rad", w.overshoot});
    if (wr.initial_state_empty) {
      rep.reason =
          "the initial state is already an inevitable-violation state: its admissible "
          "set is empty (" +
          wr.lower_constraint + " needs u >= " + Format(w.intervals.back().lower) + " rad/s, " +
          wr.upper_constraint + " allows u <= " + Format(w.intervals.back().upper) + " rad/s)";
    } else {
      rep.reason = "after " + std::to_string(w.controls.size()) + " admissible steps (" +
                   w.strategy + ") " + wr.lower_constraint +
                   (wr.lower_where.empty() ? "" : " (" + wr.lower_where + ")") + " and " +
                   wr.upper_constraint +
                   (wr.upper_where.empty() ? "" : " (" + wr.upper_where + ")") +
                   " admit no common control: they cross by " + Format(w.crossing) + " rad/s";
    }
    if (w.overshoot > 0.0)
      rep.reason += "; braking at full rate from there, the joint passes its position limit by " +
                    Format(w.overshoot) + " rad";
    // Reformulations of F_P.
    const bool fp_involved =
        (w.upper_row >= 0 && set.rows()[static_cast<size_t>(w.upper_row)].builtin == "F_P") ||
        (w.lower_row >= 0 && set.rows()[static_cast<size_t>(w.lower_row)].builtin == "F_P");
    if (fp_involved && options.analyse_reformulations && !control_specs.empty()) {
      const double acc_up = std::fabs(system.limit_lower[2]),
                   acc_lo = std::fabs(system.limit_upper[2]);
      const double range_lost = std::max(acc_up, acc_lo) * dt * dt / 8.0;
      Reformulated p1 = AnalyseReformulation(schema, control_specs, estate_specs, "F_P'",
                                             system.joint, initial, options, true);
      if (p1.compiled) {
        const bool proved = p1.induction.status == InductionStatus::kProved;
        rep.metrics.push_back({"reformulated_F_P'_proved", proved ? 1.0 : 0.0});
        rep.metrics.push_back({"range_lost_rad", range_lost});
        if (proved) {
          rep.metrics.push_back({"reformulated_F_P'_k", static_cast<double>(p1.induction.k)});
          rep.metrics.push_back({"reformulated_F_P'_min_margin_sampled_rad_per_s",
                                 p1.induction.step.min_width_sampled});
        }
        // Speed lost near the limit: F_P* (exact) minus F_P' at the distance where the joint
        // can still stop from full speed.
        std::string speed_text;
        Reformulated p2 = AnalyseReformulation(schema, control_specs, estate_specs, "F_P*",
                                               system.joint, initial, options, false);
        if (p2.compiled && std::isfinite(system.limit_upper[0])) {
          double lost = 0.0;
          const double d_stop = system.limit_upper[1] * system.limit_upper[1] / (2.0 * acc_up);
          for (int i = 1; i <= 400; ++i) {
            const double q = system.limit_upper[0] - d_stop * i / 400.0;
            lost = std::max(lost, UpperPositionBound(p2.set, p2.system, q) -
                                      UpperPositionBound(p1.set, p1.system, q));
          }
          rep.metrics.push_back({"speed_lost_rad_per_s", lost});
          speed_text = ", and up to " + Format(lost) +
                       " rad/s of approach speed near the limit compared with the exact bound F_P*";
        }
        rep.recommendations.push_back(
            std::string("replace F_P by F_P' (eq 26-29): re-analysed, ") +
            (proved ? "proved compatible by k-induction (k = " + std::to_string(p1.induction.k) +
                          ", smallest admissible-interval width " +
                          Format(p1.induction.step.min_width_sampled) + " rad/s)"
                    : std::string("not proved: ") + p1.induction.reason) +
            "; it costs " + Format(range_lost) + " rad of range at each limit (|qdd| dt^2 / 8)" +
            speed_text);
        rep.recommendations.push_back(
            "or replace F_P by F_P* (exact discrete braking bound): least conservative, but tight "
            "(the admissible interval is a single point on the fastest approach), so a "
            "double-precision controller can find it empty by rounding; add a slack");
      }
    } else {
      rep.recommendations.push_back("no reformulation is known for " + wr.lower_constraint +
                                    " against " + wr.upper_constraint +
                                    ": reformulate the constraints or guarantee an ASB");
    }
  };

  // 1. Witness search first: a falsified set needs no proof attempt.
  if (options.progress) options.progress("joint " + system.joint_name + ": witness search");
  reachability::BmcOptions bo;
  bo.max_depth = options.bmc_depth;
  bo.deadline = options.deadline;
  const reachability::BmcResult bmc = reachability::SearchJointWitness(set, system, initial, bo);
  if (bmc.found) {
    report_falsified(bmc.witness);
    return out;
  }

  // 2. k-induction.
  reachability::InductionOptions io;
  io.max_k = options.max_k;
  io.max_boxes = options.max_boxes;
  io.deadline = options.deadline;
  io.cache = options.proof_cache;
  if (options.progress) {
    const std::string name = system.joint_name;
    auto progress = options.progress;
    io.progress = [name, progress](int k, int m, long boxes) {
      // k = 0: the bounded check that follows an induction which did not prove the set.
      progress("joint " + name + ": " +
               (k > 0 ? "k-induction k=" + std::to_string(k) + " m=" : "bounded check m=") +
               std::to_string(m) + ", " + std::to_string(boxes) + " boxes");
    };
  }
  out.induction = reachability::ProveJointCompatibility(set, system, initial, io);
  const reachability::InductionResult& ind = out.induction;
  rep.metrics.push_back({"boxes", static_cast<double>(ind.total_boxes)});
  rep.metrics.push_back({"bmc_runs", static_cast<double>(bmc.runs)});
  if (ind.status == InductionStatus::kProved) {
    out.proved = true;
    rep.verdict = Verdict::kCertified;
    rep.evidence = Evidence::kProved;
    rep.metrics.push_back({"k", static_cast<double>(ind.k)});
    // The smallest admissible-interval width met while proving (sampled at box points: the
    // proved bound is the next metric).
    rep.metrics.push_back({"min_margin_sampled_rad_per_s", ind.step.min_width_sampled});
    rep.metrics.push_back({"min_margin_proved_lower_bound_rad_per_s", ind.step.min_margin_proved});
    rep.metrics.push_back({"proof_leaves", static_cast<double>(ind.step.leaves)});
    if (UsesBuiltin(set, system, "F_P'")) {
      const double range_lost =
          std::max(std::fabs(system.limit_lower[2]), std::fabs(system.limit_upper[2])) * dt * dt /
          8.0;
      rep.metrics.push_back({"range_lost_rad", range_lost});
    }
    rep.reason = "proved by " + std::to_string(ind.k) +
                 "-induction over the joint's e-state limits: every admissible step from a state "
                 "with a non-empty admissible set reaches one";
    return out;
  }
  rep.verdict = Verdict::kInconclusive;
  rep.evidence = Evidence::kSampled;
  rep.reason = ind.reason;
  if (ind.status != InductionStatus::kBaseViolation && ind.bounded_steps >= 0) {
    // The base obligations cover every admissible control from the whole initial set: a
    // proved bound on how soon a violation can occur, whatever the verdict.
    rep.metrics.push_back({"bounded_check_steps", static_cast<double>(ind.bounded_steps)});
    rep.reason += "; proved for every admissible control: no state reachable within " +
                  std::to_string(ind.bounded_steps) + " steps has an empty admissible set";
  }
  rep.reason += "; no witness in " + bmc.description;
  if (ind.status == InductionStatus::kTight) {
    out.tight = true;
    rep.metrics.push_back({"min_margin_rad_per_s", 0.0});
    rep.warnings.push_back(
        "the admissible interval shrinks to a single point (margin 0 within rounding): a "
        "double-precision controller can find it empty; add a slack to the position bound or "
        "use F_P'");
  }
  if (ind.status == InductionStatus::kBaseViolation) {
    // The base case's counterexample is a point (σ0, θ_0 … θ_{m−1}) where every hypothesis
    // holds in interval arithmetic: its path is a witness once replayed.
    const reachability::BnbOutcome& f = ind.last_failure;
    const reachability::JointState start = reachability::StartOfPoint(
        system, f.point, {initial.box[0].mid(), initial.box[1].mid(), initial.box[2].mid()});
    const auto v = std::min(f.point.size(), static_cast<size_t>(system.num_tracked()));
    const std::vector<double> thetas(f.point.begin() + static_cast<std::ptrdiff_t>(v),
                                     f.point.end());
    reachability::JointWitness w;
    if (reachability::WitnessFromControlFractions(
            set, system, start, thetas,
            "found by the complete bounded check of the proof's base case (" +
                std::to_string(f.steps) + " steps, every admissible control)",
            &w)) {
      report_falsified(w);
      return out;
    }
    rep.reason = ind.reason +
                 " (found by the proof's base case; its replay in double precision "
                 "did not confirm it, so it is not reported as a witness)";
  }
  return out;
}

}  // namespace ccert::analyzer
