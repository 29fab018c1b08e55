#include "reachability/internal/replay_check.h"

#include <algorithm>
#include <memory>

#include "reachability/internal/box_store.h"
#include "reachability/internal/exact_decision.h"
#include "reachability/internal/leaf_analysis.h"

namespace ccert::reachability::internal {
namespace {

class TreeReplay {
 public:
  TreeReplay(const JointSystem& system, Engine* engine, const Box& root, int m,
             const InductionOptions& options, const std::vector<ProofNode>& tree, BnbOutcome* out)
      : system_(system),
        engine_(engine),
        m_(m),
        options_(options),
        tree_(tree),
        out_(out),
        analyser_(engine, m),
        store_(root, options, out) {}

  // True when the tree is a proof; otherwise false, with why not in `*error` ("node i: …"),
  // or with out->status kBudget at the deadline.
  bool Run(std::string* error) {
    while (!store_.empty()) {
      const Box box = store_.Pop();
      ++out_->boxes;
      if (OutOfBudget(options_, m_, out_->boxes, false)) {
        out_->status = BnbStatus::kBudget;
        return false;
      }
      const std::string why = next_node_ >= tree_.size()
                                  ? std::string("the tree ends before the box does")
                                  : Follow(box, tree_[next_node_]);
      if (!why.empty()) return Fail(why, error);
      ++next_node_;
    }
    if (next_node_ != tree_.size()) return Fail("the tree has nodes beyond the box", error);
    return true;
  }

 private:
  bool Fail(const std::string& why, std::string* error) {
    *error = "node " + std::to_string(next_node_) + ": " + why;
    out_->status = BnbStatus::kUndecided;
    return false;
  }

  // Applies one node to its box; "" when it is sound there, otherwise why not.
  std::string Follow(const Box& box, const ProofNode& node) {
    switch (node.kind) {
      case ProofNode::kSplit:
        return FollowSplit(box, node);
      case ProofNode::kCases:
        return FollowCases(box, node);
      case ProofNode::kProved:
      case ProofNode::kPruned:
        return CheckLeaf(box, node);
      case ProofNode::kExact:
        return CheckExactLeaf(box);
    }
    return "unknown node kind";
  }

  std::string FollowSplit(const Box& box, const ProofNode& node) {
    if (node.dim < 0 || node.dim >= engine_->n) return "split dimension out of range";
    const Interval& x = box.x[static_cast<size_t>(node.dim)];
    const double at = node.midpoint ? x.mid() : node.at;
    if (!(x.lower() < at && at < x.upper())) return "split point outside its box";
    Box lo_half = box, hi_half = box;
    lo_half.x[static_cast<size_t>(node.dim)] = Interval(x.lower(), at);
    hi_half.x[static_cast<size_t>(node.dim)] = Interval(at, x.upper());
    store_.PushHalves(lo_half, hi_half);
    return "";
  }

  std::string FollowCases(const Box& box, const ProofNode& node) {
    if (!engine_->jet.splittable()) return "case split on non-static rows";
    if (node.step < 0 || node.step >= m_ || (node.side != 1 && node.side != -1))
      return "case split step or side out of range";
    const auto& slot = node.side < 0 ? box.cases.lower : box.cases.upper;
    if (slot[static_cast<size_t>(node.step)] >= 0) return "case split on a bound already fixed";
    const std::vector<int>& sides = engine_->jet.sides();
    if (node.rows != RowsOfSide(system_, sides, node.side))
      return "case split does not list every row of its side";
    store_.PushChildren(CaseChildren(box, sides, node.step, node.side, box.depth));
    return "";
  }

  std::string CheckLeaf(const Box& box, const ProofNode& node) {
    const Analysis a = analyser_.Analyse(box, true);
    if (node.kind == ProofNode::kPruned && !a.pruned)
      return "a pruned leaf is not pruned on re-analysis";
    if (node.kind == ProofNode::kProved && !a.pruned) {
      if (!a.proved) return "a proved leaf is not proved on re-analysis";
      out_->min_margin_proved = std::min(out_->min_margin_proved, a.margin);
    }
    ++out_->leaves;
    return "";
  }

  // An exact leaf is decided again, in exact arithmetic, on the box the replay reached.
  std::string CheckExactLeaf(const Box& box) {
    if (!exact_) exact_ = std::make_unique<ExactDecider>(*engine_);
    const ExactDecision d = exact_->Decide(box);
    if (!d.proved) return "an exactly decided leaf is not proved on re-decision (" + d.why + ")";
    out_->min_margin_proved = std::min(out_->min_margin_proved, 0.0);
    ++out_->leaves;
    ++out_->exact_leaves;
    return "";
  }

  const JointSystem& system_;
  Engine* engine_;
  int m_;
  const InductionOptions& options_;
  const std::vector<ProofNode>& tree_;
  BnbOutcome* out_;
  LeafAnalyser analyser_;
  BoxStore store_;
  size_t next_node_ = 0;
  std::unique_ptr<ExactDecider> exact_;
};

}  // namespace

bool ReplayProofTree(const JointSystem& system, Engine* engine, const Box& root, int m,
                     const InductionOptions& options, const std::vector<ProofNode>& tree,
                     BnbOutcome* out, std::string* error) {
  return TreeReplay(system, engine, root, m, options, tree, out).Run(error);
}

}  // namespace ccert::reachability::internal
