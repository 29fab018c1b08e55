// k-induction for the decoupled joint problem (DESIGN.md §3.2): proves that the admissible
// interval of a joint is non-empty on every reachable state, by branch-and-bound with
// interval arithmetic and mean-value forms over boxes of (σ0, θ_0 … θ_{k−1}).
// Depends on constraints/ and reachability/ only.
//
// Soundness argument.
// * Property. Q(σ) := σ ∈ D ∧ L(σ) ≤ U(σ), with D the box of the e-state limits (slightly
//   widened, JointSystem::domain) over the tracked dimensions, and [L, U] the admissible
//   interval of the joint's rows (inactive rows ignored). D is part of Q, so its invariance
//   is proved, never assumed.
// * Controls. Every admissible u at σ is u = L(σ) + θ (U(σ) − L(σ)) for some θ ∈ [0, 1].
//   This map is one fixed function of (σ, θ) (the exact row semantics, guards included), so
//   covering θ ∈ [0, 1]^k covers every admissible control sequence, and the hypothesis
//   "u_i admissible" holds by construction wherever L ≤ U.
// * Obligation. For m steps from a box X0: for all σ0 ∈ X0, θ ∈ [0, 1]^m, if Q(σ_i) for all
//   i < m then Q(σ_m). Base: X0 = initial set, m = 0 … k−1. Step: X0 = D, m = k. Base and
//   step together give Q on every reachable state (strong induction on the step count).
// * Boxes. A box is pruned when a hypothesis certainly fails on all of it (L(σ_i) > U(σ_i) or
//   σ_i ∉ D for some i < m); proved when every conclusion (D bounds of σ_m, and
//   U_r(σ_m) − L_s(σ_m) ≥ 0 for every upper row r and lower row s, a = 0 rows b ≥ 0) has a
//   non-negative lower bound, from the natural interval extension intersected with the
//   mean-value form (IntervalJet gradients; used only when the jet is smooth). Intermediate
//   states are clamped into D, which changes nothing where the hypothesis σ_i ∈ D holds.
//   Rows whose guard is undecided on a box count as possibly active in the conclusion and
//   give a non-smooth hull in the control map. A row whose coefficient sign is undecided
//   makes the box undecided (never proved).
// * Failure is never a verdict: a point where every hypothesis certainly holds and a
//   conclusion certainly fails is a counterexample to induction (the caller tries k + 1;
//   in the base case it is a real reachable violation); a point whose conclusion encloses 0
//   is "tight" (margin zero within rounding); boxes below the resolution are "undecided".
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "constraints/constraint_set.h"
#include "reachability/interval.h"
#include "reachability/joint_system.h"

namespace ccert::reachability {

/// What a conclusion of the obligation is about.
struct ConclusionId {
  enum Kind { kDomainLower, kDomainUpper, kPair, kConstantRow, kIndeterminate } kind;
  int a = -1;  // state dimension (domain), upper row (pair), row (constant / indeterminate)
  int b = -1;  // lower row (pair)
  bool operator==(const ConclusionId&) const = default;
};

/// Human-readable: "q(k) <= D.upper", "F_P'(j0, upper) vs F_A(j0, lower)".
std::string DescribeConclusion(const constraints::ConstraintSet& set, const ConclusionId& id);

/// A node of a branch-and-bound proof tree, in preorder. The root box is the obligation's
/// (tracked state dims of σ0 in the order q, q̇, q̈, then θ_0 … θ_{m−1} ∈ [0, 1]).
/// * kSplit: the box is cut at `at` along `dim`; two children (lower part first).
/// * kCases: the binding row of the lower (side −1) or upper (side +1) bound of the
///   admissible interval at step `step` is fixed, one child per row in `rows` (ConstraintSet
///   row indices, every row of that side); each child adds the hypothesis that its row binds.
/// * kProved / kPruned: a leaf; `margin` is, for a proved leaf, a sound lower bound of the
///   admissible-interval width at σ_m over the leaf [rad/s] (+∞ when no pair bounds it).
struct ProofNode {
  /// kExact: a leaf proved by exact arithmetic with margin 0 (internal/exact_decision.h),
  /// where intervals find the margin 0 within rounding.
  enum Kind { kSplit, kCases, kProved, kPruned, kExact } kind = kProved;
  int dim = -1;
  double at = 0.0;
  /// A kSplit at the midpoint of its box (Interval::mid, as the search always cuts): a
  /// certificate stores no point for it, and a replay cuts at its own box's midpoint.
  bool midpoint = false;
  int step = -1;
  int side = 0;
  std::vector<int> rows;
  double margin = 0.0;
};

enum class BnbStatus {
  kProved,          // every box proved or pruned
  kCounterexample,  // a point: hypotheses hold, a conclusion fails
  kTight,           // a point: hypotheses hold, a conclusion is 0 within rounding
  kUndecided,       // a box at the resolution limit is neither
  kBudget,          // time or box budget exhausted
};
const char* BnbStatusName(BnbStatus status);

struct BnbOutcome {
  BnbStatus status = BnbStatus::kUndecided;
  int steps = 0;              // m
  std::vector<double> point;  // counterexample / tight / undecided point (box coords)
  ConclusionId failing{ConclusionId::kIndeterminate};
  double failing_value = 0.0;   // the conclusion's value at the point (midpoint)
  std::vector<ProofNode> tree;  // when proved (and kept), preorder
  bool tree_complete = false;   // every node was kept (options.max_kept_nodes not reached)
  long leaves = 0;              // proved + pruned leaves
  long exact_leaves = 0;        // of which proved in exact arithmetic with margin 0 (kExact)
  long exact_tried = 0;         // exact decisions tried (proved or not)
  long exact_branches = 0;      // branches those evaluated (InductionOptions::max_exact_work)
  long boxes = 0;
  double min_margin_proved = 0.0;  // min over proved leaves of their margin [rad/s]
  /// Smallest admissible-interval width at σ_m seen at a concrete point where every
  /// hypothesis holds (an upper bound of the true minimum) [rad/s], and the point.
  double min_width_sampled = 0.0;
  std::vector<double> min_width_point;
};

class ProofCache;

struct InductionOptions {
  int max_k = 2;  // the default of analyzer::AnalysisOptions too
  /// When the induction does not prove the set, the base obligations (every admissible control
  /// from the initial set) go on up to this many steps: a complete bounded check. A
  /// counterexample there is a real violation; a proof says how soon one cannot occur.
  int bounded_steps = 4;
  long max_boxes = 4'000'000;  // per obligation
  bool keep_tree = true;
  long max_kept_nodes = 4'000'000;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Called every ~20000 boxes with (k, m, boxes so far); k = 0 in the bounded check.
  std::function<void(int, int, long)> progress;
  /// Proofs shared with other joints (reachability/proof_cache.h), or null. A shared proof is
  /// used only after CheckProofTree accepts it for this joint; otherwise the obligation is
  /// searched as without a cache.
  ProofCache* cache = nullptr;
  /// Where intervals find a margin 0 within rounding (a tight point, or a box at the
  /// resolution limit), decide the box in exact arithmetic (internal/exact_decision.h)
  /// before giving up. Off: such a box ends the search as kTight.
  bool exact_decisions = true;
  /// Branches the exact decisions may evaluate per obligation (a count: the same on every
  /// machine; one branch is one exact evaluation of the path, ~0.1–0.5 ms); once spent, a
  /// tight point ends the search as kTight.
  long max_exact_work = 5000;
};

/// The initial set of one joint as a box per state dimension.
struct JointInitialBox {
  std::array<Interval, kNumStateDims> box;
};

/// One obligation: for all σ0 ∈ x0 (tracked dims) and θ ∈ [0, 1]^m, Q along the path ⇒
/// Q(σ_m). Exposed for tests and the certificate.
BnbOutcome ProveObligation(const constraints::ConstraintSet& set, const JointSystem& system,
                           const std::array<Interval, kNumStateDims>& x0, int m,
                           const InductionOptions& options);

/// The re-check of a proof tree by CheckProofTree.
struct TreeCheck {
  bool ok = false;
  std::string error;  // why not, with the preorder index of the node
  long leaves = 0;
  long exact_leaves = 0;    // leaves re-decided in exact arithmetic (margin 0)
  double min_margin = 0.0;  // re-computed lower bound of the admissible-interval width [rad/s]
};

/// Re-checks `tree` as a proof of the obligation (set, system, x0, m) without searching: it
/// builds the root box from x0 itself, follows the tree's splits (each must cut inside its
/// box) and case splits (each must list every row of its side, so the children cover the
/// box), and re-analyses every leaf from scratch (a proved leaf must be proved again, a pruned
/// one pruned again). Nothing the search computed (margins, bounds, statuses) is trusted; the
/// trusted base is the row semantics (constraints/), the interval arithmetic and the leaf
/// analysis (natural extension, mean-value forms, monotonicity faces, relaxations), and for
/// kExact leaves the exact decision (internal/exact_decision.h: GMP rationals; the
/// multipliers CGAL's LP finds are re-checked in rationals).
TreeCheck CheckProofTree(const constraints::ConstraintSet& set, const JointSystem& system,
                         const std::array<Interval, kNumStateDims>& x0, int m,
                         const std::vector<ProofNode>& tree);

enum class InductionStatus {
  kProved,         // base (from the initial set) and step at k
  kBaseViolation,  // the base case found a reachable state with an empty set
  kNotInductive,   // counterexamples to induction up to max_k (no verdict)
  kTight,          // margin zero within rounding somewhere: cannot decide with intervals
  kInconclusive,   // undecided box, budget, unsupported problem
};
const char* InductionStatusName(InductionStatus status);

struct InductionResult {
  InductionStatus status = InductionStatus::kInconclusive;
  std::string reason;
  int k = 0;                     // the k proved (or the last tried)
  BnbOutcome step;               // the step obligation at k (leaves when proved)
  std::vector<BnbOutcome> base;  // when proved: the base obligations m = 0 … k − 1
  BnbOutcome last_failure;       // the obligation that stopped the search (CTI, tight, …)
  bool failure_in_base = false;
  long total_boxes = 0;
  /// Every state reachable from the initial set in at most this many steps, under every
  /// admissible control, has a non-empty admissible set and lies in D (proved by the base
  /// obligations); −1 when not even the initial set was proved.
  int bounded_steps = -1;
};

/// k-induction for k = 1 … options.max_k, then (when not proved) the complete bounded check
/// up to options.bounded_steps. Sound: kProved only when every obligation was proved;
/// kBaseViolation only from a base obligation's counterexample. Precondition:
/// system.HasFiniteDomain().
InductionResult ProveJointCompatibility(const constraints::ConstraintSet& set,
                                        const JointSystem& system, const JointInitialBox& initial,
                                        const InductionOptions& options);

/// The start state σ0 of a point of an obligation's box: its first system.num_tracked()
/// coordinates are σ0's tracked dimensions (in the order q, q̇, q̈), θ_0 … follow; the
/// dimensions not tracked take `untracked`'s values.
std::array<double, kNumStateDims> StartOfPoint(
    const JointSystem& system, const std::vector<double>& point,
    const std::array<double, kNumStateDims>& untracked = {0.0, 0.0, 0.0});

/// The path of a point of an obligation's box in double precision: the states σ_0 … σ_m
/// and the controls u_0 … u_{m−1} the θ map gives. For turning counterexamples into
/// witnesses and for reports.
struct PointPath {
  std::vector<std::array<double, kNumStateDims>> states;
  std::vector<double> controls;
};
PointPath PathOfPoint(const constraints::ConstraintSet& set, const JointSystem& system, int m,
                      const std::vector<double>& point);

}  // namespace ccert::reachability
