#include "reachability/internal/box_store.h"

#include <chrono>
#include <cstdint>
#include <utility>

namespace ccert::reachability::internal {

Box RootBox(const Engine& engine, const std::array<Interval, kNumStateDims>& x0) {
  Box root;
  for (int i = 0; i < engine.jet.num_state_vars(); ++i)
    root.x[static_cast<size_t>(i)] =
        x0[static_cast<size_t>(engine.jet.dims()[static_cast<size_t>(i)])];
  for (int i = engine.jet.num_state_vars(); i < engine.n; ++i)
    root.x[static_cast<size_t>(i)] = Interval(0.0, 1.0);
  return root;
}

std::vector<int> RowsOfSide(const JointSystem& system, const std::vector<int>& sides, int side) {
  std::vector<int> rows;
  for (size_t k = 0; k < sides.size(); ++k)
    if (sides[k] == side) rows.push_back(system.rows[k]);
  return rows;
}

std::vector<Box> CaseChildren(const Box& box, const std::vector<int>& sides, int step, int side,
                              int child_depth) {
  std::vector<Box> children;
  for (size_t k = 0; k < sides.size(); ++k) {
    if (sides[k] != side) continue;
    Box child = box;
    child.depth = child_depth;
    auto& slot = side < 0 ? child.cases.lower : child.cases.upper;
    slot[static_cast<size_t>(step)] = static_cast<std::int8_t>(k);
    children.push_back(child);
  }
  return children;
}

bool OutOfBudget(const InductionOptions& options, int m, long boxes, bool count_boxes) {
  // Every 1024 boxes, and at the first: an obligation started after the deadline stops at once.
  if ((boxes & 1023) != 0 && boxes != 1) return false;
  if (std::chrono::steady_clock::now() > options.deadline ||
      (count_boxes && boxes > options.max_boxes))
    return true;
  if (options.progress && boxes % 20480 == 0) options.progress(0, m, boxes);
  return false;
}

BoxStore::BoxStore(const Box& root, const InductionOptions& options, BnbOutcome* out)
    : keep_tree_(options.keep_tree), max_kept_nodes_(options.max_kept_nodes), out_(out) {
  out_->tree_complete = options.keep_tree;
  stack_.push_back(root);
}

void BoxStore::Emit(ProofNode node) {
  if (!keep_tree_) return;
  if (static_cast<long>(out_->tree.size()) >= max_kept_nodes_) {
    out_->tree_complete = false;
    return;
  }
  out_->tree.push_back(std::move(node));
}

}  // namespace ccert::reachability::internal
