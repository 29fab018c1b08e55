#include "reachability/joint_induction.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "reachability/internal/box_store.h"
#include "reachability/internal/obligation_search.h"
#include "reachability/internal/path_evaluator.h"
#include "reachability/internal/replay_check.h"
#include "reachability/proof_cache.h"

namespace ccert::reachability {

std::string DescribeConclusion(const constraints::ConstraintSet& set, const ConclusionId& id) {
  auto label = [&](int row) {
    return row >= 0 && row < set.num_rows() ? set.rows()[static_cast<size_t>(row)].label
                                            : std::string("?");
  };
  switch (id.kind) {
    case ConclusionId::kDomainLower:
      return std::string(StateDimName(id.a)) + " >= its lower limit";
    case ConclusionId::kDomainUpper:
      return std::string(StateDimName(id.a)) + " <= its upper limit";
    case ConclusionId::kPair:
      return label(id.a) + " (upper bound) >= " + label(id.b) + " (lower bound)";
    case ConclusionId::kConstantRow:
      return label(id.a) + " holds (it does not depend on u)";
    case ConclusionId::kIndeterminate:
      return label(id.a) + " has a coefficient of u of undecided sign";
  }
  return "?";
}

const char* BnbStatusName(BnbStatus status) {
  switch (status) {
    case BnbStatus::kProved:
      return "proved";
    case BnbStatus::kCounterexample:
      return "counterexample";
    case BnbStatus::kTight:
      return "tight";
    case BnbStatus::kUndecided:
      return "undecided";
    case BnbStatus::kBudget:
      return "budget";
  }
  return "?";
}

const char* InductionStatusName(InductionStatus status) {
  switch (status) {
    case InductionStatus::kProved:
      return "proved";
    case InductionStatus::kBaseViolation:
      return "base_violation";
    case InductionStatus::kNotInductive:
      return "not_inductive";
    case InductionStatus::kTight:
      return "tight";
    case InductionStatus::kInconclusive:
      return "inconclusive";
  }
  return "?";
}
namespace {

using internal::kInf;

// The branch-and-bound of one obligation. With `replay`, it searches nothing: it follows the
// given proof tree from the root box it builds itself, checks that every split cuts inside
// its box and every case split lists every row of its side, and re-analyses every leaf
// (status kProved only when every leaf is re-proved or re-pruned and the tree is consumed
// exactly; otherwise kUndecided with `replay_error`).
BnbOutcome RunObligation(const constraints::ConstraintSet& set, const JointSystem& system,
                         const std::array<Interval, kNumStateDims>& x0, int m,
                         const InductionOptions& options, const std::vector<ProofNode>* replay,
                         std::string* replay_error) {
  BnbOutcome out;
  out.steps = m;
  out.min_margin_proved = kInf;
  out.min_width_sampled = kInf;
  internal::Engine engine(set, system, m);
  if (engine.n > kMaxJetDims) {
    out.status = BnbStatus::kUndecided;
    return out;
  }
  const internal::Box root = internal::RootBox(engine, x0);
  const bool settled = replay != nullptr
                           ? internal::ReplayProofTree(system, &engine, root, m, options, *replay,
                                                       &out, replay_error)
                           : internal::SearchObligation(system, &engine, root, m, options, &out);
  if (!settled) return out;
  out.status = BnbStatus::kProved;
  if (!std::isfinite(out.min_width_sampled)) out.min_width_sampled = out.min_margin_proved;
  return out;
}

// The admissible-interval width at σ_m of a point of an obligation's box, or +∞ when some
// hypothesis is not certain there.
double SampledWidthAt(const constraints::ConstraintSet& set, const JointSystem& system, int m,
                      const std::vector<double>& point) {
  internal::Engine engine(set, system, m);
  if (engine.n > kMaxJetDims || static_cast<int>(point.size()) != engine.n) return kInf;
  internal::Point p{};
  std::copy(point.begin(), point.end(), p.begin());
  engine.RunPoint(p, internal::Cases());
  const internal::PathEvaluator<Interval>& pt = engine.point;
  if (!pt.certain || pt.pruned || pt.indeterminate || !pt.has_width) return kInf;
  return pt.width.mid();
}

}  // namespace

BnbOutcome ProveObligation(const constraints::ConstraintSet& set, const JointSystem& system,
                           const std::array<Interval, kNumStateDims>& x0, int m,
                           const InductionOptions& options) {
  if (options.cache == nullptr) return RunObligation(set, system, x0, m, options, nullptr, nullptr);
  const std::string key = ObligationKey(set, system, x0, m);
  bool owner = false;
  if (const auto shared = options.cache->Claim(key, &owner)) {
    std::vector<ProofNode> tree = RemapTreeRows(shared->tree, shared->rows, system.rows);
    std::string error;
    BnbOutcome out = RunObligation(set, system, x0, m, options, &tree, &error);
    if (out.status == BnbStatus::kProved) {
      // The replay samples no point: the width at the other joint's narrowest point, when
      // every hypothesis holds there for this joint too, is this joint's sampled width.
      if (!shared->min_width_point.empty()) {
        const double w = SampledWidthAt(set, system, m, shared->min_width_point);
        if (std::isfinite(w)) {
          out.min_width_sampled = w;
          out.min_width_point = shared->min_width_point;
        }
      }
      out.tree_complete = options.keep_tree;
      if (options.keep_tree) out.tree = std::move(tree);
      return out;
    }
    // Not a proof for this joint (the key matched, the rows did not): search as usual.
  }
  // The owner keeps its tree for the others, and publishes whatever happens.
  struct Publisher {
    ProofCache* cache;
    const std::string* key;
    std::shared_ptr<const ProofCache::Proof> proof;
    ~Publisher() {
      if (cache != nullptr) cache->Publish(*key, std::move(proof));
    }
  } publisher{owner ? options.cache : nullptr, &key, nullptr};
  InductionOptions search = options;
  search.keep_tree = options.keep_tree || owner;
  BnbOutcome out = RunObligation(set, system, x0, m, search, nullptr, nullptr);
  if (owner && out.status == BnbStatus::kProved && out.tree_complete)
    publisher.proof = std::make_shared<const ProofCache::Proof>(
        ProofCache::Proof{out.tree, system.rows, out.min_width_point});
  if (!options.keep_tree) {
    out.tree = {};
    out.tree_complete = false;
  }
  return out;
}

TreeCheck CheckProofTree(const constraints::ConstraintSet& set, const JointSystem& system,
                         const std::array<Interval, kNumStateDims>& x0, int m,
                         const std::vector<ProofNode>& tree) {
  TreeCheck check;
  InductionOptions options;
  options.keep_tree = false;
  const BnbOutcome out = RunObligation(set, system, x0, m, options, &tree, &check.error);
  check.ok = out.status == BnbStatus::kProved;
  if (!check.ok && check.error.empty()) check.error = BnbStatusName(out.status);
  check.leaves = out.leaves;
  check.exact_leaves = out.exact_leaves;
  check.min_margin = out.min_margin_proved;
  return check;
}

namespace {

// The verdict of a base obligation that was not proved.
void SetBaseFailure(const constraints::ConstraintSet& set, int m_base, BnbOutcome base,
                    InductionResult* result) {
  result->failure_in_base = true;
  if (base.status == BnbStatus::kCounterexample &&
      base.failing.kind != ConclusionId::kDomainLower &&
      base.failing.kind != ConclusionId::kDomainUpper) {
    result->status = InductionStatus::kBaseViolation;
    result->reason = "a state reachable in " + std::to_string(m_base) +
                     " steps from the initial set has an empty admissible set";
  } else if (base.status == BnbStatus::kCounterexample) {
    result->status = InductionStatus::kInconclusive;
    result->reason = "a state reachable in " + std::to_string(m_base) +
                     " steps from the initial set leaves the e-state limits (" +
                     DescribeConclusion(set, base.failing) + " fails)";
  } else if (base.status == BnbStatus::kTight) {
    result->status = InductionStatus::kTight;
    result->reason = "tight: margin 0 within rounding (" + DescribeConclusion(set, base.failing) +
                     ") on a state reachable from the initial set";
  } else {
    result->status = InductionStatus::kInconclusive;
    result->reason = std::string("base case ") + BnbStatusName(base.status);
  }
  result->last_failure = std::move(base);
}

// The verdict of a step obligation at k that was not proved. A counterexample to induction
// (kNotInductive) lets the caller try k + 1; anything else ends the induction.
void SetStepFailure(const constraints::ConstraintSet& set, int k, BnbOutcome step,
                    InductionResult* result) {
  result->failure_in_base = false;
  if (step.status == BnbStatus::kCounterexample) {
    result->status = InductionStatus::kNotInductive;
    result->reason = "counterexample to induction at k = " + std::to_string(k) + " (" +
                     DescribeConclusion(set, step.failing) + " fails)";
  } else if (step.status == BnbStatus::kTight) {
    result->status = InductionStatus::kTight;
    result->reason = "tight: margin 0 within rounding (" + DescribeConclusion(set, step.failing) +
                     " is 0 at a state of the induction step)";
  } else if (step.status == BnbStatus::kBudget) {
    result->status = InductionStatus::kInconclusive;
    result->reason =
        "time or box budget exhausted in the induction step at k = " + std::to_string(k);
  } else {
    result->status = InductionStatus::kInconclusive;
    result->reason =
        "undecided box at the resolution limit in the induction step at k = " + std::to_string(k) +
        " (" + DescribeConclusion(set, step.failing) + ")";
  }
  result->last_failure = std::move(step);
}

// The complete bounded check after an induction that did not prove the set: base
// obligations from the one after the last proved, up to options.bounded_steps (and the
// jet's dimensions). Only a real violation changes the verdict; a tight, undecided or
// budget-limited depth ends the check and keeps the induction's reason.
void ExtendBoundedCheck(const constraints::ConstraintSet& set, const JointSystem& system,
                        const JointInitialBox& initial, const InductionOptions& options,
                        InductionResult* result) {
  const int deepest = std::min(options.bounded_steps, kMaxJetDims - system.num_tracked());
  for (int m = result->bounded_steps + 1; m >= 1 && m <= deepest; ++m) {
    InductionOptions base_options = options;
    base_options.progress = options.progress
                                ? std::function<void(int, int, long)>(
                                      [&](int, int step, long b) { options.progress(0, step, b); })
                                : nullptr;
    BnbOutcome base = ProveObligation(set, system, initial.box, m, base_options);
    result->total_boxes += base.boxes;
    if (base.status == BnbStatus::kProved) {
      result->bounded_steps = m;
      continue;
    }
    if (base.status == BnbStatus::kCounterexample &&
        base.failing.kind != ConclusionId::kDomainLower &&
        base.failing.kind != ConclusionId::kDomainUpper)
      SetBaseFailure(set, m, std::move(base), result);
    return;
  }
}

}  // namespace

InductionResult ProveJointCompatibility(const constraints::ConstraintSet& set,
                                        const JointSystem& system, const JointInitialBox& initial,
                                        const InductionOptions& options) {
  InductionResult result;
  if (!system.HasFiniteDomain()) {
    result.status = InductionStatus::kInconclusive;
    result.reason = "a tracked state dimension of joint " + system.joint_name +
                    " has no finite limit, so the domain D is unbounded";
    return result;
  }
  const int max_k = std::min(options.max_k, kMaxJetDims - system.num_tracked());
  // Proved base obligations m = 0, 1, …: the one of iteration k is m = k − 1; the earlier
  // ones were proved by the earlier iterations.
  std::vector<BnbOutcome> bases;
  for (int k = 1; k <= max_k; ++k) {
    result.k = k;
    // Base: Q on every state reachable in fewer than k steps from the initial set.
    const int m_base = k - 1;
    InductionOptions base_options = options;
    base_options.progress = options.progress
                                ? std::function<void(int, int, long)>(
                                      [&](int, int m, long b) { options.progress(k, m, b); })
                                : nullptr;
    BnbOutcome base = ProveObligation(set, system, initial.box, m_base, base_options);
    result.total_boxes += base.boxes;
    if (base.status != BnbStatus::kProved) {
      SetBaseFailure(set, m_base, std::move(base), &result);
      return result;
    }
    result.bounded_steps = m_base;
    bases.push_back(std::move(base));
    InductionOptions step_options = options;
    step_options.progress = base_options.progress;
    BnbOutcome step = ProveObligation(set, system, system.domain, k, step_options);
    result.total_boxes += step.boxes;
    if (step.status == BnbStatus::kProved) {
      result.status = InductionStatus::kProved;
      result.step = std::move(step);
      result.base = std::move(bases);
      return result;
    }
    SetStepFailure(set, k, std::move(step), &result);
    if (result.status != InductionStatus::kNotInductive) break;  // k + 1 only after a CTI
  }
  ExtendBoundedCheck(set, system, initial, options, &result);
  return result;
}

std::array<double, kNumStateDims> StartOfPoint(const JointSystem& system,
                                               const std::vector<double>& point,
                                               const std::array<double, kNumStateDims>& untracked) {
  std::array<double, kNumStateDims> s = untracked;
  size_t v = 0;
  for (int d = 0; d < kNumStateDims; ++d)
    if (system.tracked[static_cast<size_t>(d)] && v < point.size())
      s[static_cast<size_t>(d)] = point[v++];
  return s;
}

PointPath PathOfPoint(const constraints::ConstraintSet& set, const JointSystem& system, int m,
                      const std::vector<double>& point) {
  PointPath path;
  JointRowEvaluator<double> rows(set, system);
  std::array<double, kNumStateDims> s = StartOfPoint(system, point);
  const auto v = static_cast<size_t>(system.num_tracked());
  path.states.push_back(s);
  for (int i = 0; i < m; ++i) {
    const AdmissibleInterval ai = PointAdmissibleInterval(system, rows.Evaluate(s));
    const double theta = point[v + static_cast<size_t>(i)];
    const double w = ai.upper - ai.lower;
    const double u = ai.lower + theta * (i + 1 < m ? std::fmax(w, 0.0) : w);
    path.controls.push_back(u);
    s = Step(s, u, system.dt);
    path.states.push_back(s);
  }
  return path;
}

}  // namespace ccert::reachability
