#include "reachability/internal/obligation_search.h"

#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

#include "reachability/internal/bisection.h"
#include "reachability/internal/box_store.h"
#include "reachability/internal/exact_decision.h"
#include "reachability/internal/leaf_analysis.h"
#include "reachability/internal/point_probes.h"

namespace ccert::reachability::internal {
namespace {

class ObligationSearch {
 public:
  ObligationSearch(const JointSystem& system, Engine* engine, const Box& root, int m,
                   const InductionOptions& options, BnbOutcome* out)
      : system_(system),
        engine_(engine),
        m_(m),
        options_(options),
        out_(out),
        analyser_(engine, m),
        bisection_(engine, &analyser_, root),
        probes_(engine, out),
        store_(root, options, out) {}

  bool Run() {
    while (!store_.empty()) {
      const Box box = store_.Pop();
      ++out_->boxes;
      if (OutOfBudget(options_, m_, out_->boxes, true)) {
        out_->status = BnbStatus::kBudget;
        out_->tree.clear();
        return false;
      }
      if (!Expand(box)) return false;
    }
    return true;
  }

 private:
  // Settles or cuts one box; false when the search ends there.
  bool Expand(const Box& box) {
    const Analysis a = analyser_.Analyse(box, true);
    if (a.pruned || a.proved) {
      SettleLeaf(box, a);
      return true;
    }
    // Once a tight point was seen, boxes that fail by little are tried exactly before they
    // are cut: near a set where the margin is exactly 0, intervals fail on every box down
    // to the resolution limit.
    bool exact_tried = false;
    if (tight_seen_ && a.undecided_step < 0 && ExactAllowed() && Stalled(box, a.worst)) {
      exact_tried = true;
      if (SettleExactly(box)) return true;
    }
    const bool have_failing = a.worst_index >= 0;
    IntervalJet failing;
    ConclusionId failing_id{ConclusionId::kIndeterminate};
    if (have_failing) {
      failing = analyser_.conclusions()[static_cast<size_t>(a.worst_index)].value;
      failing_id = analyser_.conclusions()[static_cast<size_t>(a.worst_index)].id;
    }
    const IntervalJet* failing_or_null = have_failing ? &failing : nullptr;
    if (probes_.FindsFailure(box, failing_or_null, analyser_.monotonicity())) {
      // A point whose conclusion is 0 within rounding: decide the box exactly, else cut on
      // (the resolution limit then ends the search as tight).
      if (out_->status != BnbStatus::kTight || !ExactAllowed()) return false;
      tight_seen_ = true;
      if (!exact_tried && SettleExactly(box)) return true;
      out_->status = BnbStatus::kUndecided;
    }
    // Case split on the binding row where the bound of the admissible interval is a kink.
    if (a.undecided_step >= 0) {
      SplitCases(box, a.undecided_step, a.undecided_side, a.worst);
      return true;
    }
    const int split = bisection_.Choose(box, failing_id, failing_or_null, a.worst);
    if (split < 0) {
      if (!exact_tried && ExactAllowed() && SettleExactly(box)) return true;
      StopAtResolution(box, failing_id, a.worst);
      return false;
    }
    Bisect(box, split, a.worst);
    return true;
  }

  void SettleLeaf(const Box& box, const Analysis& a) {
    ++out_->leaves;
    ProofNode leaf;
    leaf.kind = a.pruned ? ProofNode::kPruned : ProofNode::kProved;
    if (a.proved) {
      leaf.margin = a.margin;
      out_->min_margin_proved = std::min(out_->min_margin_proved, a.margin);
      if (analyser_.box_has_width())
        probes_.SampleNarrowCorner(box, analyser_.box_width(), analyser_.monotonicity());
    }
    store_.Emit(std::move(leaf));
  }

  bool ExactAllowed() const {
    return options_.exact_decisions && out_->exact_branches < options_.max_exact_work;
  }

  // A leaf proved in exact arithmetic (margin 0), or false.
  bool SettleExactly(const Box& box) {
    if (!exact_) exact_ = std::make_unique<ExactDecider>(*engine_);
    const ExactDecision d = exact_->Decide(box);
    ++out_->exact_tried;
    out_->exact_branches += d.branches;
    if (!d.proved) return false;
    ++out_->leaves;
    ++out_->exact_leaves;
    out_->min_margin_proved = std::min(out_->min_margin_proved, 0.0);
    ProofNode leaf;
    leaf.kind = ProofNode::kExact;
    store_.Emit(std::move(leaf));
    return true;
  }

  // A box near a tight set: its failing bound is small, or stopped improving under the cuts
  // (intervals cannot decide a floor or min_over near its switch at any box size).
  static bool Stalled(const Box& box, double worst) {
    return worst > -kNearlyTight || (box.parent_worst < 0.0 && worst <= 0.75 * box.parent_worst);
  }

  void SplitCases(const Box& box, int step, int side, double worst) {
    const std::vector<int>& sides = engine_->jet.sides();
    ProofNode node;
    node.kind = ProofNode::kCases;
    node.step = step;
    node.side = side;
    node.rows = RowsOfSide(system_, sides, side);
    std::vector<Box> children = CaseChildren(box, sides, step, side, box.depth + 1);
    for (Box& child : children) child.parent_worst = worst;
    store_.Emit(std::move(node));
    store_.PushChildren(children);
  }

  // At the resolution limit: zero within resolution is tight, anything else undecided.
  void StopAtResolution(const Box& box, const ConclusionId& failing_id, double worst) {
    const Point centre = CentreOf(box, engine_->n);
    out_->point = std::vector<double>(centre.begin(), centre.begin() + engine_->n);
    out_->failing = failing_id;
    out_->failing_value = worst;
    out_->status = worst >= -1e-9 ? BnbStatus::kTight : BnbStatus::kUndecided;
    out_->tree.clear();
  }

  void Bisect(const Box& box, int split, double worst) {
    auto [lo_half, hi_half] = Halves(box, split);
    lo_half.parent_worst = hi_half.parent_worst = worst;
    ProofNode node;
    node.kind = ProofNode::kSplit;
    node.dim = split;
    node.at = lo_half.x[static_cast<size_t>(split)].upper();
    node.midpoint = true;  // Halves cuts at Interval::mid
    store_.Emit(std::move(node));
    store_.PushHalves(lo_half, hi_half);
  }

  const JointSystem& system_;
  Engine* engine_;
  int m_;
  const InductionOptions& options_;
  BnbOutcome* out_;
  LeafAnalyser analyser_;
  Bisection bisection_;
  PointProbes probes_;
  BoxStore store_;
  std::unique_ptr<ExactDecider> exact_;
  bool tight_seen_ = false;
  // A failing lower bound above −this (in the conclusion's unit, rad or rad/s) is "nearly
  // tight" once a tight point was seen.
  static constexpr double kNearlyTight = 1e-6;
};

}  // namespace

bool SearchObligation(const JointSystem& system, Engine* engine, const Box& root, int m,
                      const InductionOptions& options, BnbOutcome* out) {
  return ObligationSearch(system, engine, root, m, options, out).Run();
}

}  // namespace ccert::reachability::internal
