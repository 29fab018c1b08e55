// Box store of the k-induction branch-and-bound (joint_induction.h): the root box of an
// obligation, the depth-first work list (lower part first), case-split children, the budget
// check, and the preorder proof tree the search emits. Analyses nothing.
// Private to reachability/.
#pragma once

#include <array>
#include <vector>

#include "reachability/internal/path_evaluator.h"
#include "reachability/interval.h"
#include "reachability/joint_induction.h"
#include "reachability/joint_system.h"

namespace ccert::reachability::internal {

// The obligation's root box: x0 over the tracked state dims of σ0, then θ ∈ [0, 1]^m.
Box RootBox(const Engine& engine, const std::array<Interval, kNumStateDims>& x0);

// The ConstraintSet rows of the joint rows on `side` (−1 lower, +1 upper), in row order.
std::vector<int> RowsOfSide(const JointSystem& system, const std::vector<int>& sides, int side);

// The children of the case split of `box` at (step, side): one per joint row of that side, in
// row order, each forcing its row to bind; at depth `child_depth`.
std::vector<Box> CaseChildren(const Box& box, const std::vector<int>& sides, int step, int side,
                              int child_depth);

// At the first box and every 1024: true when the deadline (or, with `count_boxes`,
// options.max_boxes) is exceeded; otherwise reports progress every 20480 boxes.
bool OutOfBudget(const InductionOptions& options, int m, long boxes, bool count_boxes);

class BoxStore {
 public:
  // Starts with the root box; out->tree_complete = options.keep_tree.
  BoxStore(const Box& root, const InductionOptions& options, BnbOutcome* out);

  bool empty() const { return stack_.empty(); }
  Box Pop() {
    const Box box = stack_.back();
    stack_.pop_back();
    return box;
  }
  // The halves of a cut; the lower one is taken next.
  void PushHalves(const Box& lower, const Box& upper) {
    stack_.push_back(upper);
    stack_.push_back(lower);
  }
  // Children in order; the first is taken next.
  void PushChildren(const std::vector<Box>& children) {
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack_.push_back(*it);
  }
  // Appends a node to the preorder tree when it is kept (options.keep_tree, max_kept_nodes).
  void Emit(ProofNode node);

 private:
  std::vector<Box> stack_;
  bool keep_tree_;
  long max_kept_nodes_;
  BnbOutcome* out_;
};

}  // namespace ccert::reachability::internal
