#include "reachability/internal/obligation_search.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "reachability/internal/bisection.h"
#include "reachability/internal/box_store.h"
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
    const bool have_failing = a.worst_index >= 0;
    IntervalJet failing;
    ConclusionId failing_id{ConclusionId::kIndeterminate};
    if (have_failing) {
      failing = analyser_.conclusions()[static_cast<size_t>(a.worst_index)].value;
      failing_id = analyser_.conclusions()[static_cast<size_t>(a.worst_index)].id;
    }
    const IntervalJet* failing_or_null = have_failing ? &failing : nullptr;
    if (probes_.FindsFailure(box, failing_or_null, analyser_.monotonicity())) return false;
    // Case split on the binding row where the bound of the admissible interval is a kink.
    if (a.undecided_step >= 0) {
      SplitCases(box, a.undecided_step, a.undecided_side);
      return true;
    }
    const int split = bisection_.Choose(box, failing_id, failing_or_null);
    if (split < 0) {
      StopAtResolution(box, failing_id, a.worst);
      return false;
    }
    Bisect(box, split);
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

  void SplitCases(const Box& box, int step, int side) {
    const std::vector<int>& sides = engine_->jet.sides();
    ProofNode node;
    node.kind = ProofNode::kCases;
    node.step = step;
    node.side = side;
    node.rows = RowsOfSide(system_, sides, side);
    const std::vector<Box> children = CaseChildren(box, sides, step, side, box.depth + 1);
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

  void Bisect(const Box& box, int split) {
    auto [lo_half, hi_half] = Halves(box, split);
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
};

}  // namespace

bool SearchObligation(const JointSystem& system, Engine* engine, const Box& root, int m,
                      const InductionOptions& options, BnbOutcome* out) {
  return ObligationSearch(system, engine, root, m, options, out).Run();
}

}  // namespace ccert::reachability::internal
