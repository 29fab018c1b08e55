// Exact decisions of one box of a k-induction obligation where intervals find a margin of 0
// within rounding (kTight): the obligation's path is evaluated with exact forms
// (exact_form.h), branch by branch; on each branch every conclusion c that intervals do not
// prove must be a multilinear polynomial for which multipliers μ ≥ 0 exist, found and then
// re-checked in rational arithmetic, with c + Σ μ_i g_i ≥ 0 at every vertex of the box, g_i
// the branch's hypotheses (g_i ≤ 0). A multilinear function's minimum over a box is at a
// vertex, so c ≥ −Σ μ_i g_i ≥ 0 wherever the hypotheses hold: the box is proved, with margin 0.
// Private to reachability/.
#pragma once

#include <memory>
#include <string>

#include "reachability/internal/path_evaluator.h"

namespace ccert::reachability::internal {

struct ExactDecision {
  bool proved = false;
  int branches = 0;  // branches evaluated
  std::string why;   // when not proved
};

class ExactDecider {
 public:
  explicit ExactDecider(const Engine& engine);
  ~ExactDecider();
  ExactDecider(const ExactDecider&) = delete;
  ExactDecider& operator=(const ExactDecider&) = delete;

  ExactDecision Decide(const Box& box);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ccert::reachability::internal
