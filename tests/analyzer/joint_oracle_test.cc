// An independent cross-check of the joint analysis (issue 15): random single-joint problems
// (asymmetric limits, δt from 1e-4 to 0.1 s, built-in and user position bounds, point and
// box initial sets) go through `ccert check`'s analysis, and a brute-force oracle that shares
// nothing with it but the case loader checks every answer:
//   - certified: the oracle drives the joint with greedy, bang-bang and random admissible
//     controls from the corners of the initial set and must never meet an empty admissible
//     set (a clear one: L − U above 1e-9 relative, so that rounding cannot fake it);
//   - falsified: the witness is replayed from its σ_0 with the oracle's own arithmetic; every
//     control must lie in [L, U] (to 1e-9 relative) and the last state's set must be empty.
// The oracle evaluates rows by walking the expression trees as written
// (ConstraintSet::EvaluateRowDirect), not through the lowered programs the analysis uses, and
// takes a and b of each affine row from two evaluations at u = 0 and u = 1.
// The counts of each verdict are printed; inconclusive ones are allowed but counted. The
// problems run on two threads (AnalyzeCase shares no state between runs).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "analyzer/check.h"
#include "constraints/case_file.h"

namespace ccert::analyzer {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Problem {
  double q_min, q_max, qd, qdd, dt;
  std::string family;             // what the position rows are
  std::vector<std::string> rows;  // control_constraints entries (YAML lines)
  std::string initial;            // the body of `initial:`
};

std::string Number(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string CaseText(const Problem& p) {
  std::string text =
      "ccert: 1\nname: oracle\nrobot:\n  chain:\n    name: one_link\n    joints:\n"
      "      - {name: j0, link: l0, type: revolute, axis: [0, 0, 1]}\n"
      "control: {level: velocity, dt: " +
      Number(p.dt) +
      ", execution: exact}\n"
      "limits:\n  position: {min: " +
      Number(p.q_min) + ", max: " + Number(p.q_max) + "}\n  velocity: " + Number(p.qd) +
      "\n  acceleration: " + Number(p.qdd) +
      "\nestate_constraints:\n  - builtin: f_P\ncontrol_constraints:\n";
  for (const std::string& row : p.rows) text += "  - " + row + "\n";
  return text + "  - builtin: F_V\n  - builtin: F_A\ninitial:\n" + p.initial + "asb: none\n";
}

// A random problem whose traversals fit a few thousand steps: the range is at most 1500 steps
// at full speed, the speed is reached within 1500 steps.
Problem RandomProblem(std::mt19937_64& rng, int index) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Problem p;
  p.dt = std::pow(10.0, -4.0 + 3.0 * unit(rng));
  p.qd = 0.2 + 2.8 * unit(rng);
  p.qdd = std::max(0.5 + 19.5 * unit(rng), p.qd / (1500.0 * p.dt));
  // Sometimes |q̈| δt exceeds the velocity limit (u = 0 is then always admissible).
  if (index % 11 == 5) p.qdd = 2.0 * p.qd / p.dt;
  const double reach = std::min(2.0, 1500.0 * p.qd * p.dt);
  p.q_max = reach * (0.05 + 0.95 * unit(rng));
  p.q_min = -reach * (0.05 + 0.95 * unit(rng));
  const std::string c = Number(std::vector<double>{0.5, 1.0, 1.5, 1.9, 2.5}[index % 5]);
  switch (index % 4) {
    case 0:
      p.family = "F_P";
      p.rows = {"builtin: F_P"};
      break;
    case 1:
      p.family = "F_P'";
      p.rows = {"builtin: \"F_P'\""};
      break;
    case 2:
      p.family = "sqrt(c·q̈·d), c = " + c;
      p.rows = {"{name: up, for_each: joint, expression: \"u[j] <= sqrt(" + c +
                    " * qdd_max[j] * max(q_max[j] - q[j], 0))\"}",
                "{name: down, for_each: joint, expression: \"u[j] >= -sqrt(" + c +
                    " * qdd_max[j] * max(q[j] - q_min[j], 0))\"}"};
      break;
    default:
      p.family = "F_P'+shift";
      // The braking bound one step earlier: conservative, hence compatible.
      p.rows = {
          "{name: up, for_each: joint, expression: \"u[j] <= max(0, sqrt(2 * qdd_max[j] * "
          "max(q_max[j] - "
          "q[j], 0)) - qdd_max[j] * dt)\"}",
          "{name: down, for_each: joint, expression: \"u[j] >= min(0, -sqrt(2 * qdd_max[j] * "
          "max(q[j] - "
          "q_min[j], 0)) + qdd_max[j] * dt)\"}"};
      break;
  }
  const double q0 = p.q_min + (p.q_max - p.q_min) * (0.2 + 0.6 * unit(rng));
  if (index % 3 == 2) {
    const double w = 0.05 * (p.q_max - p.q_min);
    p.initial = "  q: {min: [" + Number(q0 - w) + "], max: [" + Number(q0 + w) +
                "]}\n  qd: {min: [" + Number(-0.1 * p.qd) + "], max: [" + Number(0.1 * p.qd) +
                "]}\n";
  } else {
    p.initial = "  q: [" + Number(q0) + "]\n";
  }
  return p;
}

struct State {
  double q = 0, qd = 0, qdd = 0;
};

struct Interval {
  double lo = -kInf, hi = kInf;
  bool blocked = false;  // a row with a = 0 and b < 0
  // Clearly empty: by more than rounding could explain.
  bool ClearlyEmpty() const {
    if (blocked) return true;
    const double scale = 1.0 + std::fabs(lo) + std::fabs(hi);
    return lo - hi > 1e-9 * scale;
  }
};

// The oracle's own evaluation of [L, U] at σ, from the rows' expression trees.
class Oracle {
 public:
  explicit Oracle(const constraints::Case& c) : c_(c) {}

  Interval At(const State& s) const {
    const double q[1] = {s.q}, qd[1] = {s.qd}, qdd[1] = {s.qdd};
    const constraints::EStateView<double> sigma{q, qd, qdd, {}, {}};
    Interval out;
    const double zero[1] = {0.0}, one[1] = {1.0};
    for (int r = 0; r < c_.constraints.num_rows(); ++r) {
      const auto g0 = c_.constraints.EvaluateRowDirect(r, sigma, zero);
      if (!g0.active) continue;
      const auto g1 = c_.constraints.EvaluateRowDirect(r, sigma, one);
      const double a = g1.residual - g0.residual;  // g(u) = a u + g0 ≤ 0
      if (a > 0) {
        out.hi = std::min(out.hi, -g0.residual / a);
      } else if (a < 0) {
        out.lo = std::max(out.lo, -g0.residual / a);
      } else if (g0.residual > 0) {
        out.blocked = true;
      }
    }
    return out;
  }

  State Step(const State& s, double u) const {
    const double dt = c_.control.dt;
    return {s.q + u * dt, u, (u - s.qd) / dt};
  }

  // Runs `choose(step, interval)` from σ_0 for at most `steps` steps; true when a clearly
  // empty set is met (the oracle's witness).
  template <typename Choose>
  bool Run(State s, int steps, Choose choose, std::string* where) const {
    for (int k = 0; k <= steps; ++k) {
      const Interval i = At(s);
      if (i.ClearlyEmpty()) {
        *where = "step " + std::to_string(k) + " at q = " + Number(s.q) + ", qd = " + Number(s.qd) +
                 ": L = " + Number(i.lo) + " > U = " + Number(i.hi);
        return true;
      }
      if (i.lo > i.hi) return false;  // empty by rounding only: not the oracle's to judge
      s = Step(s, std::clamp(choose(k, i), i.lo, i.hi));
    }
    return false;
  }

 private:
  const constraints::Case& c_;
};

// The oracle's search for an empty set from the corners of the initial set.
bool OracleFindsEmptySet(const constraints::Case& c, const Problem& p, std::mt19937_64& rng,
                         std::string* where) {
  const Oracle oracle(c);
  const double horizon = 3.0 * ((p.q_max - p.q_min) / p.qd + p.qd / p.qdd);
  const int steps = std::min(12000, static_cast<int>(horizon / p.dt) + 50);
  std::vector<State> starts;
  const auto& init = c.initial;
  for (double q : {init.q_min[0], init.q_max[0]})
    for (double qd : {init.qd_min[0], init.qd_max[0]}) starts.push_back({q, qd, init.qdd_min[0]});
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const State& s0 : starts) {
    const auto upper = [](int, const Interval& i) { return i.hi; };
    const auto lower = [](int, const Interval& i) { return i.lo; };
    if (oracle.Run(s0, steps, upper, where) || oracle.Run(s0, steps, lower, where)) return true;
    for (int switch_at = 1; switch_at < steps; switch_at *= 3) {
      const auto up_then_down = [switch_at](int k, const Interval& i) {
        return k < switch_at ? i.hi : i.lo;
      };
      const auto down_then_up = [switch_at](int k, const Interval& i) {
        return k < switch_at ? i.lo : i.hi;
      };
      if (oracle.Run(s0, steps, up_then_down, where) || oracle.Run(s0, steps, down_then_up, where))
        return true;
    }
    for (int run = 0; run < 3; ++run) {
      const double bias = run == 0 ? 0.5 : (run == 1 ? 0.95 : 0.05);
      const auto random = [&](int, const Interval& i) {
        const double r = std::clamp(bias + 0.1 * (unit(rng) - 0.5), 0.0, 1.0);
        return std::isfinite(i.lo) && std::isfinite(i.hi) ? i.lo + r * (i.hi - i.lo)
                                                          : (r > 0.5 ? i.hi : i.lo);
      };
      if (oracle.Run(s0, steps, random, where)) return true;
    }
  }
  return false;
}

// Replays a falsified analysis' witness with the oracle's arithmetic; empty when it holds.
std::string WitnessProblem(const constraints::Case& c, const WitnessReport& w) {
  const Oracle oracle(c);
  const TraceColumn* q = w.Column("q_rad");
  const TraceColumn* qd = w.Column("qd_rad_per_s");
  const TraceColumn* qdd = w.Column("qdd_rad_per_s2");
  const TraceColumn* u = w.Column("u_rad_per_s");
  if (!q || !qd || !qdd || !u) return "the witness lacks a column";
  State s{q->values[0], qd->values[0], qdd->values[0]};
  for (size_t k = 0; k < u->values.size(); ++k) {
    const Interval i = oracle.At(s);
    const double tol = 1e-9 * (1.0 + std::fabs(i.lo) + std::fabs(i.hi));
    if (u->values[k] < i.lo - tol || u->values[k] > i.hi + tol)
      return "control " + std::to_string(k) + " = " + Number(u->values[k]) + " outside [" +
             Number(i.lo) + ", " + Number(i.hi) + "]";
    s = oracle.Step(s, u->values[k]);
  }
  const Interval last = oracle.At(s);
  if (!(last.lo > last.hi) && !last.blocked)
    return "the last state's set is not empty: [" + Number(last.lo) + ", " + Number(last.hi) + "]";
  return "";
}

// What one problem gave: its family and verdict, and the failures and notes it printed.
struct Outcome {
  std::string family, verdict;
  bool false_certificate = false, false_witness = false, inconclusive = false;
  std::string failure, note;
};

Outcome RunProblem(const Problem& p, std::uint64_t seed, const AnalysisOptions& options) {
  Outcome out;
  const std::string text = CaseText(p);
  model::LoadResult<constraints::Case> loaded = constraints::LoadCaseString(text, "oracle.yaml");
  if (!loaded.ok()) {
    out.failure = "the case does not load: " + loaded.diagnostics.Format() + text;
    return out;
  }
  const CheckResult result = AnalyzeCase(*loaded.value, options);
  const AnalysisReport* joint = nullptr;
  for (const AnalysisReport& a : result.report.analyses)
    if (a.name == "joint_compatibility(j0)") joint = &a;
  if (joint == nullptr) {
    out.failure = "no joint_compatibility(j0) analysis in\n" + text;
    return out;
  }
  out.family = p.family.substr(0, p.family.find(','));
  out.verdict = VerdictName(joint->verdict);
  if (joint->verdict == Verdict::kCertified) {
    std::mt19937_64 rng(seed);
    std::string where;
    if (OracleFindsEmptySet(*loaded.value, p, rng, &where)) {
      out.false_certificate = true;
      out.failure = "certified, but the oracle meets an empty set (" + where + ") in\n" + text;
    }
  } else if (joint->witness) {
    const std::string problem = WitnessProblem(*loaded.value, *joint->witness);
    if (!problem.empty()) {
      out.false_witness = true;
      out.failure = "the witness does not replay: " + problem + " in\n" + text;
    }
  } else {
    out.inconclusive = true;
    char line[256];
    std::snprintf(line, sizeof line, "%s, dt %g, qd %g, qdd %g, q [%g, %g]: %s: ", p.family.c_str(),
                  p.dt, p.qd, p.qdd, p.q_min, p.q_max, out.verdict.c_str());
    out.note = line + joint->reason;
  }
  return out;
}

TEST(JointOracle, NoCertifiedProblemHasAnOracleWitnessAndEveryWitnessReplays) {
  std::mt19937_64 rng(20261217);
  AnalysisOptions options;
  options.time_budget_s = 120.0;  // the box budget decides: the same verdicts on every machine
  options.max_boxes = 40000;
  options.analyse_reformulations = false;
  constexpr int kProblems = 160;
  std::vector<Problem> problems;
  for (int index = 0; index < kProblems; ++index) problems.push_back(RandomProblem(rng, index));
  // Two workers (the machine's cores); each problem's oracle has its own seed, so the
  // outcome does not depend on which worker ran it.
  std::vector<Outcome> outcomes(problems.size());
  std::atomic<size_t> next{0};
  const auto work = [&] {
    for (size_t i = next++; i < problems.size(); i = next++)
      outcomes[i] = RunProblem(problems[i], 20261217u + i, options);
  };
  std::thread helper(work);
  work();
  helper.join();
  std::map<std::string, std::map<std::string, int>> counts;  // family → verdict → count
  int false_certificates = 0, false_witnesses = 0, inconclusive = 0;
  for (const Outcome& o : outcomes) {
    if (!o.failure.empty()) ADD_FAILURE() << o.failure;
    if (o.family.empty()) continue;
    ++counts[o.family][o.verdict];
    false_certificates += o.false_certificate ? 1 : 0;
    false_witnesses += o.false_witness ? 1 : 0;
    inconclusive += o.inconclusive ? 1 : 0;
    if (o.inconclusive && std::getenv("CCERT_ORACLE_VERBOSE")) std::printf("%s\n", o.note.c_str());
  }
  std::string summary;
  for (const auto& [family, verdicts] : counts) {
    summary += "  " + family + ":";
    for (const auto& [verdict, n] : verdicts) summary += " " + verdict + " " + std::to_string(n);
    summary += "\n";
  }
  std::printf(
      "%d problems: %d false certificates, %d false witnesses, %d without a witness or "
      "proof\n%s",
      kProblems, false_certificates, false_witnesses, inconclusive, summary.c_str());
  EXPECT_EQ(false_certificates, 0);
  EXPECT_EQ(false_witnesses, 0);
  // The oracle is not vacuous: the naive F_P is falsified and F_P' certified on most problems.
  EXPECT_GE(counts["F_P"]["incompatible"] + counts["F_P"]["asb_required"], kProblems / 6);
  EXPECT_GE(counts["F_P'"]["certified"], kProblems / 12);
  // F_P' shifted by |q̈|δt has margin exactly 0 where it forces u ≤ 0: only the exact step
  // (reachability/internal/exact_decision.h) certifies it (without it: 0 of 15).
  EXPECT_GE(counts["F_P'+shift"]["certified"], kProblems / 12);
}

}  // namespace
}  // namespace ccert::analyzer
