// Bisection choice of the k-induction branch-and-bound (joint_induction.h): which dimension of
// a failing box to cut (always at its midpoint), from the gradient of the failing bound or by
// trial analysis of the halves, and the resolution below which a box is not cut. Owns no
// work list and emits no proof nodes. Private to reachability/.
#pragma once

#include <functional>
#include <utility>

#include "reachability/internal/leaf_analysis.h"
#include "reachability/internal/path_evaluator.h"
#include "reachability/joint_induction.h"

namespace ccert::reachability::internal {

// The two halves of `box` cut at the midpoint of dimension i (lower first), one level deeper.
std::pair<Box, Box> Halves(const Box& box, int i);

class Bisection {
 public:
  // `root`: the obligation's root box, whose widths set the resolution and relative widths.
  Bisection(Engine* engine, LeafAnalyser* analyser, const Box& root);

  // The dimension to cut a box that is neither proved nor pruned, or −1 at the resolution
  // limit. `failing` is its worst conclusion (null when none) and `worst` that conclusion's
  // lower bound; the trial analyses overwrite the analyser's state.
  int Choose(const Box& box, const ConclusionId& failing_id, const IntervalJet* failing,
             double worst);

 private:
  bool Splittable(const Box& box, int i) const {
    const Interval& x = box.x[static_cast<size_t>(i)];
    return x.upper() - x.lower() > min_width_[static_cast<size_t>(i)];
  }
  int ByVariation(const Box& box, const ConclusionId& failing_id, const IntervalJet& failing);
  Coords SplitGradient(const Box& box, const ConclusionId& id, const IntervalJet& c_box);
  int ByTrialHalves(const Box& box, double worst);
  struct TrialChoice {
    int split = -1;
    double score = -kInf;
  };
  // The best cut among the dimensions `candidate` accepts, by analysing both halves.
  TrialChoice TrialCuts(const Box& box, const std::function<bool(int)>& candidate);
  // A cut whose halves' summed deficit is this much (relative) better than twice the box's
  // own improves it.
  static constexpr double kImprovement = 0.01;

  Engine* engine_;
  LeafAnalyser* analyser_;
  int n_;
  int num_state_;
  Coords root_;
  Point min_width_{};
};

}  // namespace ccert::reachability::internal
