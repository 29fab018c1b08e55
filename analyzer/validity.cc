#include "analyzer/validity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "model/diagnostics.h"
#include "reachability/joint_system.h"
#include "reachability/joint_validity.h"
#include "reachability/obstacle_validity.h"

namespace ccert::analyzer {
namespace {

using reachability::ValidityQuantity;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The validity analysis' boxes per obligation; like max_boxes of the compatibility analyses
// it gives the same answer on every machine.
constexpr long kMaxBoxes = 200'000;

// A number for a sentence: the fewest significant digits (at least 3) that do not round it
// down, so a bound read from the text is still a bound. report.json keeps every digit.
std::string Num(double x) {
  if (!std::isfinite(x)) return model::FormatShortest(x);
  char buffer[40];
  for (int digits = 3; digits < 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
    if (std::strtod(buffer, nullptr) >= x) return buffer;
  }
  return model::FormatShortest(x);
}
// The same, never rounding up: for a largest admissible value (a period).
std::string NumDown(double x) {
  if (!std::isfinite(x)) return model::FormatShortest(x);
  char buffer[40];
  for (int digits = 3; digits < 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
    if (std::strtod(buffer, nullptr) <= x) return buffer;
  }
  return model::FormatShortest(x);
}

// %.17g: what the certificate records, read back exactly.
std::string Exact(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

// One e-state limit side of a joint the analysis is asked about.
struct Asked {
  reachability::ValidityAsk ask;
  int check = -1;  // index into ConstraintSet::checks()
};

std::vector<Asked> AskedOf(const constraints::Case& loaded, int joint) {
  std::vector<Asked> out;
  const constraints::JointParameters& lim = loaded.schema.joint_limits[static_cast<size_t>(joint)];
  const auto& checks = loaded.constraints.checks();
  for (size_t c = 0; c < checks.size(); ++c) {
    const constraints::RowInfo& info = checks[c];
    if (info.joint != joint || info.side == constraints::RowSide::kSingle) continue;
    const int side = info.side == constraints::RowSide::kUpper ? +1 : -1;
    reachability::ValidityAsk a;
    a.side = side;
    if (info.builtin == "f_P") {
      a.quantity = ValidityQuantity::kPosition;
      a.limit = side > 0 ? lim.q_max : lim.q_min;
    } else if (info.builtin == "f_V") {
      a.quantity = ValidityQuantity::kVelocity;
      a.limit = side > 0 ? lim.qd_max : lim.qd_min;
    } else if (info.builtin == "f_A") {
      a.quantity = ValidityQuantity::kAcceleration;
      a.limit = side > 0 ? lim.qdd_max : lim.qdd_min;
    } else if (info.builtin == "f_J") {
      a.quantity = ValidityQuantity::kJerk;
      a.limit = side > 0 ? lim.qddd_max : lim.qddd_min;
    } else {
      continue;
    }
    if (!std::isfinite(a.limit)) continue;
    out.push_back({a, static_cast<int>(c)});
  }
  return out;
}

// What a bound cannot tell from zero, per quantity (the jerk has no state box: its own range).
double ResolutionOf(const reachability::JointSystem& system, const constraints::Case& loaded,
                    ValidityQuantity q) {
  if (q != ValidityQuantity::kJerk)
    return reachability::ValidityResolution(system, static_cast<int>(q));
  const constraints::JointParameters& lim =
      loaded.schema.joint_limits[static_cast<size_t>(system.joint)];
  return 2.0 * reachability::kDomainSlack * (lim.qddd_max - lim.qddd_min);
}

std::string ModelNote(ValidityQuantity q, constraints::ExecutionModel execution) {
  using constraints::ExecutionModel;
  if (q == ValidityQuantity::kJerk)
    return "the acceleration steps at every sample under every supported execution model, so "
           "the jerk between samples is an impulse: this is the finite difference across the "
           "sample";
  if (q == ValidityQuantity::kAcceleration && execution == ExecutionModel::kExact)
    return "exact execution assumes the actuator realises the step within its limits: the "
           "acceleration is the finite difference (u - qd) / dt";
  if (q == ValidityQuantity::kAcceleration && execution == ExecutionModel::kZohVelocity)
    return "under zoh_velocity the velocity steps to u at the sample: the acceleration is an "
           "impulse wherever u differs from qd";
  return "";
}

// The report entry of one bound, and whether it is valid / falsified.
ValidityEntry EntryOf(const constraints::Case& loaded, const reachability::JointSystem& system,
                      const Asked& asked, const reachability::ValidityBound& b,
                      bool invariant_proved) {
  const constraints::ConstraintSet& set = loaded.constraints;
  ValidityEntry e;
  e.estate_constraint = set.checks()[static_cast<size_t>(asked.check)].label;
  e.quantity = reachability::ValidityQuantityName(b.quantity);
  e.unit = reachability::ValidityUnitKey(b.quantity);
  e.execution = constraints::ExecutionModelName(loaded.control.execution);
  e.limit = b.limit;
  e.allowed = b.quantity == ValidityQuantity::kPosition ? loaded.envelopes.joint : 0.0;
  e.resolution = ResolutionOf(system, loaded, b.quantity);
  e.bound = b.bound;
  e.one_period_bound = b.one_period_bound;
  e.attained = b.attained;
  e.note = ModelNote(b.quantity, loaded.control.execution);
  if (b.attained > -kInf) {
    e.state = {b.state[0], b.state[1], b.state[2]};
    e.control = b.control;
    e.time_s = b.time_fraction * system.dt;
    if (b.binding_row >= 0)
      e.protected_by.push_back(set.rows()[static_cast<size_t>(b.binding_row)].label);
    if (!b.impulsive && b.quantity == ValidityQuantity::kPosition) {  // what the report plots
      constexpr int kSamples = 41;
      e.motion_value = reachability::InPeriodMotion(b.quantity, loaded.control.execution, b.state,
                                                    b.control, system.dt, kSamples);
      for (int i = 0; i < kSamples; ++i) e.motion_time_s.push_back(system.dt * i / (kSamples - 1));
    }
  }
  const double allowed = e.allowed + e.resolution;
  if (b.attained > allowed) {
    e.status = "invalid";
    e.evidence = Evidence::kFalsified;
  } else if (invariant_proved && b.complete && b.bound <= allowed) {
    e.status = "valid";
    e.evidence = Evidence::kProved;
  } else {
    e.status = "inconclusive";
    e.evidence = Evidence::kSampled;
  }
  return e;
}

std::string DisplayUnit(const std::string& key) {
  if (key == "rad_per_s") return "rad/s";
  if (key == "rad_per_s2") return "rad/s²";
  if (key == "rad_per_s3") return "rad/s³";
  return key;
}

std::string Describe(const ValidityEntry& e) {
  const std::string unit = DisplayUnit(e.unit);
  if (e.attained == kInf) return "unbounded (an impulse)";
  if (e.bound <= e.resolution) return "not passed (to " + Num(e.resolution) + " " + unit + ")";
  return "passed by at most " + Num(e.bound) + " " + unit;
}

// The first entry whose bound passes its limit by more than the resolution: a state no
// compatibility proof covers (they are about the limits' box widened by the slack).
const ValidityEntry* Beyond(const std::vector<ValidityEntry>& entries) {
  for (const ValidityEntry& e : entries)
    if (e.bound > e.resolution) return &e;
  return nullptr;
}

class Validity : public Analysis {
 public:
  AnalysisKind kind() const override { return AnalysisKind::kValidity; }
  RowClaims Claim(const constraints::Case&) const override { return {}; }
  AnalysisOutcome Run(const constraints::Case& loaded,
                      const AnalysisContext& context) const override;
  VerifyOutcome Verify(const constraints::Case& loaded, const CertificateSection& section,
                       const std::string& file) const override;
};

reachability::JointValidityOptions OptionsOf(const constraints::Case& loaded,
                                             std::chrono::steady_clock::time_point deadline) {
  reachability::JointValidityOptions o;
  o.execution = loaded.control.execution;
  o.max_boxes = kMaxBoxes;
  o.deadline = deadline;
  return o;
}

std::vector<reachability::ValidityAsk> AsksOf(const std::vector<Asked>& asked) {
  std::vector<reachability::ValidityAsk> out;
  for (const Asked& a : asked) out.push_back(a.ask);
  return out;
}

// What the distance analysis cannot tell from 0 [m].
constexpr double kDistanceResolution = 1e-9;

// The obstacle rows (F_O, F_C): how far the true distance falls below what the row promises
// within a period (reachability/obstacle_validity.h). Valid only when it does not fall at all
// (to the resolution): the coupled proof by the witness control u = 0 holds on d_AB >= 0, and
// where d_AB < 0, F_O admits no u = 0, so a configured e_c that keeps the physical obstacle
// clear still leaves those reachable states outside every compatibility proof. None when the
// case has no row reading the geometry.
std::optional<AnalysisReport> ObstacleReport(const constraints::Case& loaded,
                                             const AnalysisContext& context) {
  const auto& rows = loaded.constraints.rows();
  if (std::none_of(rows.begin(), rows.end(),
                   [](const constraints::RowInfo& r) { return r.reads_geometry; }))
    return std::nullopt;
  if (context.progress) context.progress("validity: obstacle rows");
  AnalysisReport rep;
  rep.kind = AnalysisKind::kValidity;
  rep.name = "validity(obstacles)";
  if (std::chrono::steady_clock::now() > context.deadline) {
    rep.reason = "not analysed: time budget exhausted (" + Num(context.options.time_budget_s) +
                 " s) before the obstacle rows";
    return rep;
  }
  reachability::ObstacleValidityOptions options;
  options.deadline = context.deadline;
  reachability::ObstacleValidity ov;
  try {
    ov = reachability::AnalyseObstacleValidity(loaded, options);
  } catch (const std::exception& e) {
    rep.reason = std::string("not analysed: ") + e.what();
    return rep;
  }
  const std::string model = constraints::ExecutionModelName(loaded.control.execution);
  const double configured = loaded.envelopes.cartesian;
  double observed = 0.0;
  for (const reachability::PairValidity& p : ov.pairs) {
    ValidityEntry e;
    e.estate_constraint = "d(" + p.link + ", " + p.obstacle + ") >= 0";
    for (const constraints::RowInfo& c : loaded.constraints.checks()) {
      if (!c.reads_geometry || c.pair < 0) continue;
      const constraints::GeometricPair& g = loaded.schema.pairs[static_cast<size_t>(c.pair)];
      if (loaded.schema.link_names[static_cast<size_t>(g.link)] == p.link &&
          loaded.schema.obstacle_names[static_cast<size_t>(g.obstacle)] == p.obstacle)
        e.estate_constraint = c.label;
    }
    e.quantity = "distance";
    e.unit = "m";
    e.execution = model;
    e.allowed = configured;
    e.resolution = kDistanceResolution;
    e.bound = p.required_envelope_m;
    e.one_period_bound = p.required_envelope_m;
    e.attained = p.observed_worst_m;
    e.protected_by = {p.row_label};
    e.note =
        "the attained value is sampled (dense simulation with the project's distances), "
        "not a replayed witness";
    if (ov.complete && p.required_envelope_m <= kDistanceResolution) {
      e.status = "valid";
      e.evidence = Evidence::kProved;
    } else {
      e.status = "inconclusive";
      e.evidence = Evidence::kSampled;
    }
    observed = std::max(observed, p.observed_worst_m);
    if (std::find(rep.constraints.begin(), rep.constraints.end(), p.row_label) ==
        rep.constraints.end())
      rep.constraints.push_back(p.row_label);
    rep.validity.push_back(std::move(e));
  }
  const double required = ov.required_envelope_m;
  rep.metrics.push_back({"required_cartesian_envelope_m", required});
  rep.metrics.push_back({"configured_cartesian_envelope_m", configured});
  rep.metrics.push_back({"observed_distance_error_m", observed});
  if (std::isfinite(ov.largest_dt_s)) rep.metrics.push_back({"largest_dt_s", ov.largest_dt_s});
  const std::string where = loaded.envelopes.where.file.empty()
                                ? ""
                                : " (" + loaded.envelopes.where.file + ":" +
                                      std::to_string(loaded.envelopes.where.line) + ")";
  rep.warnings.push_back(ov.method);
  if (!ov.complete) {
    rep.reason = "not every obstacle row could be bounded: " + ov.reason_if_not;
  } else if (required <= kDistanceResolution) {
    rep.verdict = Verdict::kCertified;
    rep.evidence = Evidence::kProved;
    rep.reason =
        "the true distance never falls below what the obstacle rows promise within a "
        "period under " +
        model + " execution: d_AB >= 0 is kept";
  } else if (required <= configured) {
    rep.reason = "the distance can fall up to " + Num(required) +
                 " m below what F_O promises "
                 "within a period under " +
                 model + " execution (links rotate): e_c = " + Num(configured) +
                 " m keeps the physical obstacle clear, but at d_AB < 0 F_O "
                 "admits no u = 0, so those reachable states lie outside the coupled proof "
                 "(which holds on d_AB >= 0)";
    if (required * 4.0 < configured)
      rep.recommendations.push_back("e_c = " + Num(configured) + " m" + where + " is " +
                                    Num(std::floor(configured / required)) + "x the " +
                                    Num(required) +
                                    " m proved sufficient; the largest dt for it "
                                    "is " +
                                    NumDown(ov.largest_dt_s) + " s");
  } else {
    rep.reason = "the distance can fall up to " + Num(required) +
                 " m below what the obstacle "
                 "rows promise within a period under " +
                 model +
                 " execution, more than the "
                 "configured e_c = " +
                 Num(configured) + " m";
    rep.recommendations.push_back("set environment.envelopes.cartesian to at least " +
                                  Num(required) + " m" + where + " (proved sufficient)" +
                                  (ov.largest_dt_s > 0.0 && std::isfinite(ov.largest_dt_s)
                                       ? ", or a control period of at most " +
                                             NumDown(ov.largest_dt_s) + " s for the configured one"
                                       : ""));
    if (observed > configured)
      rep.warnings.push_back("a sampled period falls " + Num(observed) +
                             " m below the promise, more than e_c (sampled with the project's "
                             "distances, not a replayed witness: not reported as invalid)");
  }
  return rep;
}

AnalysisOutcome Validity::Run(const constraints::Case& loaded,
                              const AnalysisContext& context) const {
  AnalysisOutcome outcome;
  outcome.certificate.kind = kind();
  const reachability::JointExtraction extraction =
      reachability::ExtractJointSystems(loaded.constraints, loaded.schema);
  std::ostringstream certificate;
  const std::string model = constraints::ExecutionModelName(loaded.control.execution);
  for (const reachability::JointSystem& system : extraction.joints) {
    const std::vector<Asked> asked = AskedOf(loaded, system.joint);
    if (asked.empty()) continue;
    if (context.progress) context.progress("validity: joint " + system.joint_name);
    AnalysisReport rep;
    rep.kind = kind();
    rep.name = "validity(" + system.joint_name + ")";
    if (std::chrono::steady_clock::now() > context.deadline) {
      rep.reason = "not analysed: time budget exhausted (" + Num(context.options.time_budget_s) +
                   " s) before this joint";
      outcome.reports.push_back(std::move(rep));
      continue;
    }
    const reachability::JointValidityResult result = reachability::AnalyseJointValidity(
        loaded.constraints, system, AsksOf(asked), OptionsOf(loaded, context.deadline));
    const constraints::JointParameters& lim =
        loaded.schema.joint_limits[static_cast<size_t>(system.joint)];
    JointInfo info;
    info.name = system.joint_name;
    info.dt = system.dt;
    info.lower = {lim.q_min, lim.qd_min, lim.qdd_min, lim.qddd_min};
    info.upper = {lim.q_max, lim.qd_max, lim.qdd_max, lim.qddd_max};
    rep.joint = info;
    if (result.bounds.empty()) {
      rep.reason = "not analysed: " + result.reason;
      outcome.reports.push_back(std::move(rep));
      continue;
    }
    bool any_invalid = false, any_inconclusive = false;
    double required = 0.0, one_period = 0.0;
    const ValidityEntry* worst_invalid = nullptr;
    for (size_t i = 0; i < asked.size(); ++i) {
      rep.validity.push_back(
          EntryOf(loaded, system, asked[i], result.bounds[i], result.invariant_proved));
    }
    for (const ValidityEntry& e : rep.validity) {
      rep.constraints.push_back(e.estate_constraint);
      for (const std::string& row : e.protected_by)
        if (std::find(rep.constraints.begin(), rep.constraints.end(), row) == rep.constraints.end())
          rep.constraints.push_back(row);
      if (e.status == "invalid") {
        any_invalid = true;
        if (!worst_invalid) worst_invalid = &e;
      }
      if (e.status == "inconclusive") any_inconclusive = true;
      if (e.quantity == "position") {
        required = std::max(required, result.invariant_proved ? std::max(0.0, e.bound) : kInf);
        one_period = std::max(one_period, std::max(0.0, e.one_period_bound));
      }
    }
    const bool has_position =
        std::any_of(rep.validity.begin(), rep.validity.end(),
                    [](const ValidityEntry& e) { return e.quantity == "position"; });
    if (has_position) {
      rep.metrics.push_back({"required_joint_envelope_rad", required});
      rep.metrics.push_back({"one_period_position_overshoot_rad", one_period});
      rep.metrics.push_back({"configured_joint_envelope_rad", loaded.envelopes.joint});
    }
    if (result.invariant_proved)
      rep.metrics.push_back({"invariant_position_widening_rad", result.invariant_widening[0]});
    // "position: not passed (to 4e-07 rad); velocity: …", one clause per quantity when both
    // sides read the same.
    std::string kept;
    for (size_t i = 0; i < rep.validity.size(); ++i) {
      const ValidityEntry& e = rep.validity[i];
      const bool pair = i + 1 < rep.validity.size() && rep.validity[i + 1].quantity == e.quantity &&
                        Describe(rep.validity[i + 1]) == Describe(e);
      kept += (kept.empty() ? "" : "; ") + (pair ? e.quantity : e.estate_constraint) + " " +
              Describe(e);
      if (pair) ++i;
    }
    if (any_invalid) {
      rep.verdict = Verdict::kInvalid;
      rep.evidence = Evidence::kFalsified;
      const ValidityEntry& e = *worst_invalid;
      rep.reason =
          e.attained == kInf
              ? e.estate_constraint + " cannot hold between samples under " + model + ": " + e.note
              : e.estate_constraint + " is passed by " + Num(e.attained) + " " + e.unit +
                    " within one period from an instant-safe state under " + model +
                    " execution (allowed: " + Num(e.allowed) + ")";
      if (e.quantity == "position" && std::isfinite(required))
        rep.recommendations.push_back(
            "set environment.envelopes.joint to at least " + Num(required) +
            " rad (proved sufficient under " + model + " execution" +
            (loaded.envelopes.where.file.empty()
                 ? ")"
                 : "; configured at " + loaded.envelopes.where.file + ":" +
                       std::to_string(loaded.envelopes.where.line) + ")"));
      if (e.attained == kInf)
        rep.recommendations.push_back(
            "if the drive ramps its velocity over the period, declare `control.execution: "
            "linear_ramp`; under a velocity step no acceleration limit holds between samples");
    } else if (const ValidityEntry* beyond = Beyond(rep.validity)) {
      // Within the envelope, but outside the box every compatibility proof is about.
      rep.verdict = Verdict::kInconclusive;
      rep.evidence = Evidence::kSampled;
      rep.reason = "every e-state limit is kept within what the case allows under " + model +
                   " execution (" + kept + "), but " + beyond->estate_constraint +
                   " is passed by up to " + Num(beyond->bound) + " " + DisplayUnit(beyond->unit) +
                   ": those reachable states lie outside the limits' box on which the "
                   "compatibility analyses prove the set (under exact execution)";
      if (beyond->quantity == "position" && std::isfinite(required) &&
          loaded.envelopes.joint > 4.0 * required)
        rep.recommendations.push_back("the configured e_j = " + Num(loaded.envelopes.joint) +
                                      " rad is " +
                                      Num(std::floor(loaded.envelopes.joint / required)) +
                                      "x the " + Num(required) + " rad proved sufficient");
    } else if (any_inconclusive) {
      rep.verdict = Verdict::kInconclusive;
      rep.evidence = Evidence::kSampled;
      rep.reason = "validity could be neither proved nor falsified under " + model +
                   " execution: " + kept +
                   (result.invariant_proved ? "" : " (" + result.reason + ")");
    } else {
      rep.verdict = Verdict::kCertified;
      rep.evidence = Evidence::kProved;
      rep.reason = "every e-state limit of the joint is kept between samples under " + model +
                   " execution: " + kept;
      const double resolution = reachability::ValidityResolution(system, 0);
      if (has_position && loaded.envelopes.joint > 0.0 && required <= resolution)
        rep.recommendations.push_back(
            "the configured e_j = " + Num(loaded.envelopes.joint) + " rad is not needed under " +
            model + " execution: no period passes the position limits (to " + Num(resolution) +
            " rad)" +
            (loaded.control.execution == constraints::ExecutionModel::kExact
                 ? "; if the drive does not reach the commanded velocity at once, declare "
                   "`control.execution: linear_ramp` to size e_j for the ramp"
                 : ""));
      certificate << "joint " << system.joint << " execution " << model << " widening "
                  << Exact(result.invariant_widening[0]) << " "
                  << Exact(result.invariant_widening[1]) << " "
                  << Exact(result.invariant_widening[2]) << "\n";
      for (size_t i = 0; i < asked.size(); ++i)
        certificate << "bound " << system.joint << " " << static_cast<int>(asked[i].ask.quantity)
                    << " " << asked[i].ask.side << " " << Exact(result.bounds[i].bound) << "\n";
    }
    if (loaded.control.execution != constraints::ExecutionModel::kExact)
      rep.warnings.push_back(
          "the compatibility analyses use the exact-execution model; under " + model +
          " the samples can differ from it (by the bounds above), which they do not cover");
    outcome.reports.push_back(std::move(rep));
  }
  if (std::optional<AnalysisReport> obstacles = ObstacleReport(loaded, context)) {
    if (obstacles->verdict == Verdict::kCertified) certificate << "obstacles valid\n";
    outcome.reports.push_back(std::move(*obstacles));
  }
  outcome.certificate.body = certificate.str();
  return outcome;
}

VerifyOutcome Validity::Verify(const constraints::Case& loaded, const CertificateSection& section,
                               const std::string& file) const {
  VerifyOutcome out;
  const reachability::JointExtraction extraction =
      reachability::ExtractJointSystems(loaded.constraints, loaded.schema);
  std::istringstream in(section.body);
  std::string line;
  int line_no = section.first_line;
  struct Claimed {
    std::array<double, reachability::kNumStateDims> widening{};
    std::vector<std::pair<std::pair<int, int>, double>> bounds;  // (quantity, side) → bound
    bool seen = false;
  };
  std::vector<Claimed> claimed(extraction.joints.size());
  bool obstacles_claimed = false;
  const auto fail = [&](const std::string& what) {
    out.ok = false;
    out.error = file + ":" + std::to_string(line_no) + ":1: error: " + what;
    return out;
  };
  const std::string model = constraints::ExecutionModelName(loaded.control.execution);
  for (; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string head;
    if (!(words >> head)) continue;
    if (head == "obstacles") {
      std::string what;
      if (!(words >> what) || what != "valid") return fail("expected `obstacles valid`");
      obstacles_claimed = true;
      continue;
    }
    int joint = -1;
    if (!(words >> joint) || joint < 0 || joint >= static_cast<int>(claimed.size()))
      return fail("expected a joint index below " + std::to_string(claimed.size()));
    if (head == "joint") {
      std::string key, execution, wkey;
      Claimed& c = claimed[static_cast<size_t>(joint)];
      if (!(words >> key >> execution >> wkey >> c.widening[0] >> c.widening[1] >> c.widening[2]) ||
          key != "execution" || wkey != "widening")
        return fail("expected `joint N execution MODEL widening E_Q E_QD E_QDD`");
      if (execution != model)
        return fail("the certificate is for execution `" + execution + "`, the case says `" +
                    model + "`");
      c.seen = true;
    } else if (head == "bound") {
      int quantity = -1, side = 0;
      double value = 0.0;
      if (!(words >> quantity >> side >> value) || quantity < 0 || quantity > 3 ||
          (side != 1 && side != -1))
        return fail("expected `bound N QUANTITY SIDE VALUE`");
      claimed[static_cast<size_t>(joint)].bounds.push_back({{quantity, side}, value});
    } else {
      return fail("expected `joint` or `bound`, got `" + head + "`");
    }
  }
  for (const reachability::JointSystem& system : extraction.joints) {
    const std::vector<Asked> asked = AskedOf(loaded, system.joint);
    if (asked.empty()) continue;
    const Claimed& c = claimed[static_cast<size_t>(system.joint)];
    if (!c.seen) {
      out.missing.push_back("joint " + system.joint_name + " has no validity proof");
      continue;
    }
    // Re-derives the invariant and the bounds; each must be at most what the file claims.
    const reachability::JointValidityResult result = reachability::AnalyseJointValidity(
        loaded.constraints, system, AsksOf(asked),
        OptionsOf(loaded, std::chrono::steady_clock::time_point::max()));
    std::string problem;
    if (!result.invariant_proved) problem = "the invariant box is not proved: " + result.reason;
    for (int d = 0; d < reachability::kNumStateDims && problem.empty(); ++d)
      if (result.invariant_widening[d] > c.widening[d])
        problem = "the invariant needs a wider box than the certificate's";
    for (size_t i = 0; i < asked.size() && problem.empty(); ++i) {
      const auto key = std::pair{static_cast<int>(asked[i].ask.quantity), asked[i].ask.side};
      const auto it = std::find_if(c.bounds.begin(), c.bounds.end(),
                                   [&](const auto& b) { return b.first == key; });
      if (it == c.bounds.end())
        problem = "no bound for " +
                  loaded.constraints.checks()[static_cast<size_t>(asked[i].check)].label;
      else if (!(result.bounds[i].bound <= it->second) || !result.bounds[i].complete)
        problem = loaded.constraints.checks()[static_cast<size_t>(asked[i].check)].label +
                  ": re-derived bound " + Num(result.bounds[i].bound) +
                  " exceeds the certificate's " + Num(it->second);
    }
    const std::string name = "  validity(" + system.joint_name + "): ";
    if (problem.empty()) {
      out.lines.push_back(name + "bounds re-derived (" + std::to_string(asked.size()) +
                          " e-state limits, " + model + " execution)");
    } else {
      out.lines.push_back(name + "NOT re-proved: " + problem);
      out.ok = false;
    }
  }
  const auto& rows = loaded.constraints.rows();
  if (std::any_of(rows.begin(), rows.end(),
                  [](const constraints::RowInfo& r) { return r.reads_geometry; })) {
    if (!obstacles_claimed) {
      out.missing.push_back("the obstacle rows have no validity proof");
    } else {
      // Re-derives the bound (no sampling: the sound part only).
      reachability::ObstacleValidityOptions options;
      options.samples = 0;
      options.line_scans = 0;
      options.adversarial_steps = 0;
      std::string problem;
      try {
        const reachability::ObstacleValidity ov =
            reachability::AnalyseObstacleValidity(loaded, options);
        if (!ov.complete)
          problem = ov.reason_if_not;
        else if (ov.required_envelope_m > kDistanceResolution)
          problem = "the distance can fall " + Num(ov.required_envelope_m) +
                    " m below what the rows promise";
      } catch (const std::exception& e) {
        problem = e.what();
      }
      if (problem.empty()) {
        out.lines.push_back(
            "  validity(obstacles): bound re-derived (the distance never falls "
            "below what the obstacle rows promise)");
      } else {
        out.lines.push_back("  validity(obstacles): NOT re-proved: " + problem);
        out.ok = false;
      }
    }
  }
  return out;
}

}  // namespace

std::unique_ptr<Analysis> MakeValidityAnalysis() { return std::make_unique<Validity>(); }

}  // namespace ccert::analyzer
