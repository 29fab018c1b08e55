// Point probes of the k-induction branch-and-bound (joint_induction.h): evaluations at single
// points of a box that find a counterexample or a tight spot (ending the search) and sample
// the admissible-interval width. They only record into the BnbOutcome; they decide no box.
// Private to reachability/.
#pragma once

#include <vector>

#include "reachability/internal/leaf_analysis.h"
#include "reachability/internal/path_evaluator.h"
#include "reachability/joint_induction.h"

namespace ccert::reachability::internal {

class PointProbes {
 public:
  PointProbes(Engine* engine, BnbOutcome* out) : engine_(engine), out_(out) {}

  // Samples the admissible-interval width at σ_m at a point where every hypothesis holds
  // (into out.min_width_sampled); false when one does not hold there.
  bool SampleWidth(const Point& p, const Cases& cases);
  // Checks a point: true, with out.status / point / failing set, when every hypothesis holds
  // there and a conclusion is certainly negative (counterexample) or encloses 0 (tight).
  bool CheckPoint(const Point& p, const Cases& cases);
  // Checks the centre of a box that is neither proved nor pruned, and the corner where the
  // failing conclusion's linearisation is smallest (every corner when it is not smooth and
  // the box has at most 4 dimensions). `failing` is null when no conclusion failed.
  bool FindsFailure(const Box& box, const IntervalJet* failing, const Monotonicity& mono);
  // Samples the width at the corner of a proved box where its linearised width is least,
  // moving towards the centre while a hypothesis does not hold there (4 tries).
  void SampleNarrowCorner(const Box& box, const IntervalJet& box_width, const Monotonicity& mono);

 private:
  std::vector<double> ToVector(const Point& p) const {
    return std::vector<double>(p.begin(), p.begin() + engine_->n);
  }
  Engine* engine_;
  BnbOutcome* out_;
};

}  // namespace ccert::reachability::internal
