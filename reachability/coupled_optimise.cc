#include "reachability/coupled_optimise.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "reachability/coupled_search.h"

namespace ccert::reachability {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Objective of a state that is not instant-safe or cannot be evaluated: worse than any margin
// of an admissible set bounded by the LP box, so the optimiser leaves it.
constexpr double kRejected = 1e7;

// x ∈ [0, 1]^(3n) is the joint-limit box (q, q̇, q̈ per joint) scaled to the unit cube.
struct Problem {
  constraints::RobotEvaluator* evaluator;
  LpWorkspace workspace;
  LpBounds bounds;
  std::vector<double> lower, upper;  // the box, 3n entries
  constraints::RobotState state;
  MarginSearchResult* result;
  std::chrono::steady_clock::time_point deadline;

  void StateOf(const double* x) {
    const size_t n = state.q.size();
    for (size_t j = 0; j < n; ++j) {
      auto at = [&](size_t i) { return lower[i] + (upper[i] - lower[i]) * x[i]; };
      state.q[j] = at(3 * j);
      state.qd[j] = at(3 * j + 1);
      state.qdd[j] = at(3 * j + 2);
    }
  }

  double Objective(const double* x) {
    ++result->evaluations;
    StateOf(x);
    if (!evaluator->Evaluate(state)) return kRejected;
    if (!constraints::InstantSafe(evaluator->checks()) || OutsideJointReach(*evaluator, state))
      return kRejected;
    const FastLpResult fast = ChebyshevMargin(ViewOf(evaluator->rows()), bounds, &workspace);
    if (fast.status == FastLpStatus::kNumericalTrouble || fast.status == FastLpStatus::kBadInput)
      return kRejected;
    const double margin = fast.status == FastLpStatus::kInfeasible ? -1e6 : fast.margin;
    if (margin < result->min_margin) {
      result->min_margin = margin;
      result->best = state;
    }
    return margin;
  }
};

double Callback(unsigned, const double* x, double*, void* data) {
  Problem* p = static_cast<Problem*>(data);
  if (std::chrono::steady_clock::now() > p->deadline) return kRejected;
  return p->Objective(x);
}

// One NLopt run of `algorithm` from x (in place), with the shared problem.
void Run(nlopt_algorithm algorithm, int evaluations, Problem* p, std::vector<double>* x) {
  // NLopt's own clock stops the run at the deadline (the callback only rejects points).
  const bool timed = p->deadline != std::chrono::steady_clock::time_point::max();
  const double remaining =
      std::chrono::duration<double>(p->deadline - std::chrono::steady_clock::now()).count();
  if (timed && !(remaining > 0.0)) return;
  const unsigned dim = static_cast<unsigned>(x->size());
  nlopt_opt opt = nlopt_create(algorithm, dim);
  if (opt == nullptr) return;
  std::vector<double> lo(dim, 0.0), hi(dim, 1.0);
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_min_objective(opt, Callback, p);
  nlopt_set_maxeval(opt, evaluations);
  if (timed) nlopt_set_maxtime(opt, remaining);
  nlopt_set_stopval(opt, -1e-6);  // an empty set, clearly beyond rounding
  double f = 0.0;
  nlopt_optimize(opt, x->data(), &f);  // any outcome: the best state is kept by the callback
  nlopt_destroy(opt);
}

}  // namespace

bool OutsideJointReach(const constraints::RobotEvaluator& evaluator,
                       const constraints::RobotState& state) {
  const constraints::Case& loaded = evaluator.loaded();
  const auto& infos = loaded.constraints.rows();
  const size_t n = state.q.size();
  // Where F_A bounds a joint's deceleration, it cannot stop before its position limit even
  // in continuous time once q + q̇|q̇|/(2|q̈|) is beyond it; discrete braking takes longer.
  std::vector<char> brakes(n, 0);
  for (const constraints::RowInfo& info : infos)
    if (info.builtin == "F_A" && info.joint >= 0) brakes[static_cast<size_t>(info.joint)] = 1;
  for (size_t j = 0; j < n; ++j) {
    if (!brakes[j]) continue;
    const constraints::JointParameters& lim = loaded.schema.joint_limits[j];
    const double v = state.qd[j];
    if (v > 0.0 && state.q[j] + v * v / (2.0 * -lim.qdd_min) > lim.q_max) return true;
    if (v < 0.0 && state.q[j] - v * v / (2.0 * lim.qdd_max) < lim.q_min) return true;
  }
  // A joint whose own rows (one coefficient) admit no u.
  std::vector<double> lo, hi;
  constraints::OneJointIntervals(evaluator.rows(), kInf, &lo, &hi);
  for (size_t j = 0; j < n; ++j)
    if (lo[j] > hi[j]) return true;
  return false;
}

bool IsCoupledConflict(const constraints::ConstraintSet& set, const std::vector<int>& rows) {
  for (int row : rows) {
    const constraints::RowInfo& info = set.rows()[static_cast<size_t>(row)];
    if (info.reads_geometry || info.u_joints.size() > 1 || info.state_joints.size() > 1)
      return true;
  }
  return false;
}

MarginSearchResult SearchMinimumMargin(constraints::RobotEvaluator* evaluator,
                                       const MarginSearchOptions& options) {
  MarginSearchResult result;
  result.min_margin = kInf;
  const constraints::EStateSchema& schema = evaluator->loaded().schema;
  const int n = schema.num_joints();
  Problem p{evaluator,
            LpWorkspace(n, evaluator->loaded().constraints.num_rows()),
            CoupledLpBounds(n),
            {},
            {},
            {},
            &result,
            options.deadline};
  for (const constraints::JointParameters& lim : schema.joint_limits) {
    for (auto [lo, hi] : {std::pair{lim.q_min, lim.q_max}, std::pair{lim.qd_min, lim.qd_max},
                          std::pair{lim.qdd_min, lim.qdd_max}}) {
      // An unbounded dimension is searched at 0 only (the box must be finite).
      p.lower.push_back(std::isfinite(lo) ? lo : 0.0);
      p.upper.push_back(std::isfinite(hi) ? hi : 0.0);
    }
  }
  p.state.q.assign(static_cast<size_t>(n), 0.0);
  p.state.qd = p.state.qdd = p.state.q;
  nlopt_srand(options.seed);
  std::vector<double> x(3 * static_cast<size_t>(n), 0.5);
  Run(NLOPT_GN_CRS2_LM, options.global_evaluations, &p, &x);
  if (result.min_margin >= 0.0 && std::isfinite(result.min_margin)) {
    // Local refinement from the best state found.
    for (size_t i = 0; i < x.size(); ++i) {
      const double width = p.upper[i] - p.lower[i];
      const double value = i % 3 == 0   ? result.best.q[i / 3]
                           : i % 3 == 1 ? result.best.qd[i / 3]
                                        : result.best.qdd[i / 3];
      x[i] = width > 0.0 ? std::clamp((value - p.lower[i]) / width, 0.0, 1.0) : 0.5;
    }
    Run(NLOPT_LN_BOBYQA, options.local_evaluations, &p, &x);
  }
  if (result.min_margin < 0.0 && evaluator->Evaluate(result.best)) {
    ExactLpResult exact = ExactEmptiness(ViewOf(evaluator->rows()), p.bounds);
    // A conflict of joint rows alone is the joint analysis' to decide.
    const bool coupled = IsCoupledConflict(evaluator->loaded().constraints, exact.conflicting_rows);
    if (exact.empty && !exact.ConflictUsesBox() && coupled) result.candidate = std::move(exact);
  }
  return result;
}

}  // namespace ccert::reachability
