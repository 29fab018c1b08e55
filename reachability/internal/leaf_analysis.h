// Leaf analysis of the k-induction branch-and-bound (joint_induction.h): is a box pruned (a
// hypothesis certainly fails) or proved (every conclusion has a non-negative lower bound),
// by natural extension, mean-value forms, relaxations, monotonicity faces and a free last
// control. Decides nothing about cutting or the work list. Private to reachability/.
#pragma once

#include <cstddef>
#include <vector>

#include "reachability/internal/path_evaluator.h"
#include "reachability/interval.h"
#include "reachability/interval_jet.h"
#include "reachability/joint_induction.h"

namespace ccert::reachability::internal {

// Monotonicity of a function in box dimension i. The derivative whose sign decides it: for
// θ_i, that of ∂/∂u_i when the jet carries it (same sign, tighter enclosure).
struct Monotonicity {
  int n = 0;          // box dimensions (state dims + m)
  int num_state = 0;  // state dims of σ0
  int Dim(const IntervalJet& h, int i) const {
    const int seed = i >= num_state ? n + (i - num_state) : -1;
    return seed >= 0 && seed < h.dims() ? seed : i;
  }
  const Interval& Grad(const IntervalJet& h, int i) const { return h.grad(Dim(h, i)); }
  // The sign of ∂h/∂x_i over the box: +1 non-decreasing, −1 non-increasing, 0 unknown. Needs
  // only the partial derivative along x_i to be valid, not h smooth in every variable.
  int Sign(const IntervalJet& h, int i) const {
    const int d = Dim(h, i);
    if (d >= h.dims()) return 0;
    if (!h.smooth_in(d)) return 0;
    const Interval& g = h.grad(d);
    return g.lower() >= 0.0 ? 1 : g.upper() <= 0.0 ? -1 : 0;
  }
};

// The verdict on one box: pruned, proved (with the margin of its pair conclusions), or
// neither, with its worst conclusion and the first undecided binding row.
struct Analysis {
  bool pruned = false, proved = false;
  double worst = kInf, margin = kInf;
  int worst_index = -1;  // into LeafAnalyser::conclusions()
  int undecided_step = -1, undecided_side = 0;
};

class LeafAnalyser {
 public:
  LeafAnalyser(Engine* engine, int m);

  // Analyses `box`. `thorough`: also the expensive bounds (monotonicity faces, automatic
  // relaxation, free control) on the failing conclusions. Overwrites conclusions() and the
  // box width.
  Analysis Analyse(const Box& box, bool thorough);

  const Monotonicity& monotonicity() const { return mono_; }
  // The conclusions of the last analysed box (not pruned).
  const std::vector<Conclusion<IntervalJet>>& conclusions() const { return cs_; }
  // The admissible-interval width at σ_m over the last analysed box, when it has one.
  bool box_has_width() const { return box_has_width_; }
  const IntervalJet& box_width() const { return box_width_; }

 private:
  // The evaluations of the analysed box and its centre, so that the first level of BoundOn
  // does not evaluate them again.
  struct Evaluated {
    const std::vector<Conclusion<IntervalJet>>* conclusions;
    const std::vector<IntervalJet>* gaps;
    const std::vector<Conclusion<Interval>>* centre_conclusions;
    const std::vector<Interval>* centre_gaps;
  };
  // Evaluates the centre of the analysed box once (pcs_, pgaps_).
  void EnsureCentre(const Box& box, const Point& centre);
  bool PrunedByMeanValue(const Box& box, const Point& centre);
  std::vector<double> CheapLowerBounds(const Box& box, const Point& centre);
  double ThoroughLowerBound(const Box& box, const Point& centre, size_t k, double lower);
  double BoundOn(const Box& box, const ConclusionId& id, double lambda, size_t gap, int depth,
                 const Evaluated* at);
  double AutomaticMultiplier(const Box& box, const IntervalJet& c, const IntervalJet& g) const;
  double BoundOnMonotoneFace(const Box& box, const IntervalJet& h, const ConclusionId& id,
                             double requested, size_t gap, int depth);
  double FreeBound(const Box& box, const ConclusionId& id);

  Engine* engine_;
  int m_;
  int n_;
  Monotonicity mono_;
  std::vector<Conclusion<IntervalJet>> cs_;
  std::vector<IntervalJet> gaps_;
  std::vector<Conclusion<Interval>> pcs_;
  std::vector<Interval> pgaps_;
  bool centre_done_ = false;
  IntervalJet box_width_;
  bool box_has_width_ = false;
};

}  // namespace ccert::reachability::internal
