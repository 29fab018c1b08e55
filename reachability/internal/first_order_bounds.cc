#include "reachability/internal/first_order_bounds.h"

#include <algorithm>

namespace ccert::reachability::internal {

double MeanValueLower(const IntervalJet& f, const Interval& at_centre, const Coords& box,
                      const Point& centre, int n) {
  Interval acc = at_centre;
  for (int i = 0; i < f.dims() && i < n; ++i) {
    const Interval& x = box[static_cast<size_t>(i)];
    if (x.IsPoint()) continue;
    acc = acc + f.grad(i) * (x - Interval(centre[static_cast<size_t>(i)]));
  }
  return acc.lower();
}

double RelaxedMeanValueLower(const IntervalJet& c, const Interval& c_centre, const IntervalJet& g,
                             const Interval& g_centre, double lambda, const Coords& box,
                             const Point& centre, int n) {
  const Interval l(lambda);
  Interval acc = c_centre + l * g_centre;
  const int dims = std::max(c.dims(), g.dims());
  for (int i = 0; i < dims && i < n; ++i) {
    const Interval& x = box[static_cast<size_t>(i)];
    if (x.IsPoint()) continue;
    const Interval gc = i < c.dims() ? c.grad(i) : Interval(0.0);
    const Interval gg = i < g.dims() ? g.grad(i) : Interval(0.0);
    acc = acc + (gc + l * gg) * (x - Interval(centre[static_cast<size_t>(i)]));
  }
  return acc.lower();
}

int CandidateMultipliers(const IntervalJet& c, const IntervalJet& g, const Coords& box, int n,
                         double* out) {
  int count = 0;
  const int dims = std::min(std::max(c.dims(), g.dims()), n);
  for (int i = 0; i < dims; ++i) {
    if (box[static_cast<size_t>(i)].IsPoint()) continue;
    const Interval gc = i < c.dims() ? c.grad(i) : Interval(0.0);
    const Interval gg = i < g.dims() ? g.grad(i) : Interval(0.0);
    const double den = gg.lower() + gg.upper();
    if (den == 0.0) continue;
    const double lambda = -(gc.lower() + gc.upper()) / den;
    if (lambda > 0.0 && lambda < 1e12) out[count++] = lambda;
  }
  return count;
}

FirstOrderBound BestFirstOrderBound(const IntervalJet& c, const Interval& c_centre,
                                    const std::vector<IntervalJet>& gaps,
                                    const std::vector<Interval>& gap_centres, const Coords& box,
                                    const Point& centre, int n, bool until_proved) {
  FirstOrderBound best;
  best.lower = std::max(c.lower(), MeanValueLower(c, c_centre, box, centre, n));
  for (size_t i = 0; i < gaps.size() && !(until_proved && best.lower >= 0.0); ++i) {
    if (!gaps[i].smooth()) continue;
    double lambdas[kMaxJetDims];
    const int count = CandidateMultipliers(c, gaps[i], box, n, lambdas);
    for (int j = 0; j < count && !(until_proved && best.lower >= 0.0); ++j) {
      const double lower =
          RelaxedMeanValueLower(c, c_centre, gaps[i], gap_centres[i], lambdas[j], box, centre, n);
      if (lower > best.lower) best = {lower, lambdas[j], static_cast<int>(i)};
    }
  }
  return best;
}

}  // namespace ccert::reachability::internal
