// First-order lower bounds of a conclusion over a box (DESIGN.md §3.2): the mean-value form,
// its Lagrangian relaxation with a hypothesis g ≤ 0, and the multipliers worth trying.
// Pure functions of IntervalJet values; private to reachability/, depends on reachability/ only.
#pragma once

#include <vector>

#include "reachability/internal/path_evaluator.h"
#include "reachability/interval.h"
#include "reachability/interval_jet.h"

namespace ccert::reachability::internal {

// Lower bound of f over the box by the mean-value form about `centre` (f at the centre:
// `at_centre`), over the first n coordinates.
double MeanValueLower(const IntervalJet& f, const Interval& at_centre, const Coords& box,
                      const Point& centre, int n);

// Lower bound of c + λ g over the box by the mean-value form, for the Lagrangian relaxation
// of a conclusion c ≥ 0 under a hypothesis g ≤ 0 (λ ≥ 0: where g ≤ 0, c ≥ c + λ g).
double RelaxedMeanValueLower(const IntervalJet& c, const Interval& c_centre, const IntervalJet& g,
                             const Interval& g_centre, double lambda, const Coords& box,
                             const Point& centre, int n);

// The multipliers worth trying in RelaxedMeanValueLower. Over a box centred at its midpoint
// the bound is, up to rounding, λ·g(centre) + c(centre) − Σ_i (w_i / 2)·mag(∇c_i + λ ∇g_i):
// concave and piecewise linear in λ, each magnitude turning where the midpoint of
// ∇c_i + λ ∇g_i crosses 0. Its maximum over λ > 0 is at one of those turns, so they are the
// candidates (any λ ≥ 0 gives a sound bound; these give the best one). Returns their number.
int CandidateMultipliers(const IntervalJet& c, const IntervalJet& g, const Coords& box, int n,
                         double* out);

// The best first-order lower bound of a smooth conclusion c ≥ 0 over the box: its natural
// extension, its mean-value form, and its Lagrangian relaxation with each smooth hypothesis
// at that one's candidate multipliers (gap_centres: the hypotheses at the centre). With
// `until_proved`, stops at the first non-negative bound. `lambda` and `gap` name the
// relaxation that gave it (0 and −1: none did).
struct FirstOrderBound {
  double lower = -kInf;
  double lambda = 0.0;
  int gap = -1;
};
FirstOrderBound BestFirstOrderBound(const IntervalJet& c, const Interval& c_centre,
                                    const std::vector<IntervalJet>& gaps,
                                    const std::vector<Interval>& gap_centres, const Coords& box,
                                    const Point& centre, int n, bool until_proved);

}  // namespace ccert::reachability::internal
