#include "reachability/internal/point_probes.h"

namespace ccert::reachability::internal {

bool PointProbes::SampleWidth(const Point& p, const Cases& cases) {
  engine_->RunPoint(p, cases);
  const PathEvaluator<Interval>& pt = engine_->point;
  if (!pt.certain || pt.pruned || pt.indeterminate || !pt.has_width) return false;
  if (pt.width.mid() < out_->min_width_sampled) {
    out_->min_width_sampled = pt.width.mid();
    out_->min_width_point = ToVector(p);
  }
  return true;
}

bool PointProbes::CheckPoint(const Point& p, const Cases& cases) {
  engine_->RunPoint(p, cases);
  const PathEvaluator<Interval>& pt = engine_->point;
  if (!pt.certain || pt.pruned || pt.indeterminate) return false;
  if (pt.has_width && pt.width.mid() < out_->min_width_sampled) {
    out_->min_width_sampled = pt.width.mid();
    out_->min_width_point = ToVector(p);
  }
  for (int pass = 0; pass < 2; ++pass) {
    for (const Conclusion<Interval>& c : pt.conclusions()) {
      if (c.id.kind == ConclusionId::kIndeterminate) continue;
      const bool fails = pass == 0 ? c.value.upper() < 0.0 : c.value.lower() < 0.0;
      if (!fails) continue;
      // pass 0: certainly negative; pass 1: encloses 0 (zero within rounding).
      out_->status = pass == 0 ? BnbStatus::kCounterexample : BnbStatus::kTight;
      out_->point = ToVector(p);
      out_->failing = c.id;
      out_->failing_value = c.value.mid();
      return true;
    }
  }
  return false;
}

bool PointProbes::FindsFailure(const Box& box, const IntervalJet* failing,
                               const Monotonicity& mono) {
  const int n = engine_->n;
  const Point centre = CentreOf(box, n);
  if (CheckPoint(centre, box.cases)) return true;
  if (failing != nullptr && failing->smooth()) {
    Point corner = centre;
    for (int i = 0; i < n && i < failing->dims(); ++i) {
      const Interval& g = mono.Grad(*failing, i);
      if (g.lower() >= 0.0) corner[static_cast<size_t>(i)] = box.x[static_cast<size_t>(i)].lower();
      if (g.upper() <= 0.0) corner[static_cast<size_t>(i)] = box.x[static_cast<size_t>(i)].upper();
    }
    return corner != centre && CheckPoint(corner, box.cases);
  }
  if (n > 4) return false;
  for (int mask = 0; mask < (1 << n); ++mask) {
    Point corner = centre;
    for (int i = 0; i < n; ++i)
      corner[static_cast<size_t>(i)] = (mask >> i) & 1 ? box.x[static_cast<size_t>(i)].upper()
                                                       : box.x[static_cast<size_t>(i)].lower();
    if (CheckPoint(corner, box.cases)) return true;
  }
  return false;
}

void PointProbes::SampleNarrowCorner(const Box& box, const IntervalJet& box_width,
                                     const Monotonicity& mono) {
  // The leaves are smallest where the width is: its corner of least linearised width is a
  // sample (the reported width is then nearly independent of where cuts fell).
  const int n = engine_->n;
  Point corner = CentreOf(box, n);
  for (int i = 0; i < n && i < box_width.dims(); ++i) {
    // A heuristic (the sample is checked at its point): the width is a min − max, so its
    // gradient is a hull whose sign is rarely certain; the midpoint's is used.
    const double g = mono.Grad(box_width, i).mid();
    const Interval& x = box.x[static_cast<size_t>(i)];
    if (g > 0.0) corner[static_cast<size_t>(i)] = x.lower();
    if (g < 0.0) corner[static_cast<size_t>(i)] = x.upper();
  }
  // The narrowest states often sit on a hypothesis' boundary (where a binding row changes):
  // when the corner is outside, try points towards the centre.
  const Point centre = CentreOf(box, n);
  for (int tries = 0; tries < 4 && !SampleWidth(corner, box.cases); ++tries)
    for (int i = 0; i < n; ++i)
      corner[static_cast<size_t>(i)] =
          0.5 * (corner[static_cast<size_t>(i)] + centre[static_cast<size_t>(i)]);
}

}  // namespace ccert::reachability::internal
