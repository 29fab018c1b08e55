#include "reachability/internal/leaf_analysis.h"

#include <algorithm>
#include <cmath>

#include "reachability/internal/first_order_bounds.h"

namespace ccert::reachability::internal {

LeafAnalyser::LeafAnalyser(Engine* engine, int m)
    : engine_(engine), m_(m), n_(engine->n), mono_{engine->n, engine->jet.num_state_vars()} {}

Analysis LeafAnalyser::Analyse(const Box& box, bool thorough) {
  Analysis a;
  engine_->RunJet(box);
  if (engine_->jet.pruned) {
    a.pruned = true;
    return a;
  }
  a.undecided_step = engine_->jet.undecided_step;
  a.undecided_side = engine_->jet.undecided_side;
  const bool indeterminate = engine_->jet.indeterminate;
  cs_ = engine_->jet.conclusions();
  box_has_width_ = engine_->jet.has_width;
  if (box_has_width_) box_width_ = engine_->jet.width;
  gaps_ = engine_->jet.gaps();
  const Point centre = CentreOf(box, n_);
  centre_done_ = false;
  if (PrunedByMeanValue(box, centre)) {
    a.pruned = true;
    return a;
  }
  if (indeterminate) return a;
  // Pass 1: natural, mean-value and cheap relaxations for every conclusion.
  std::vector<double> lowers = CheapLowerBounds(box, centre);
  // Pass 2: the expensive bounds (monotonicity test, automatic relaxation, free control)
  // on the failing conclusions, worst first, while the box may still be proved.
  std::vector<size_t> order(cs_.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return lowers[x] < lowers[y]; });
  a.proved = true;
  for (size_t k : order) {
    double lower = lowers[k];
    if (lower < 0.0 && thorough && a.proved && cs_[k].id.kind != ConclusionId::kIndeterminate) {
      lower = ThoroughLowerBound(box, centre, k, lower);
      lowers[k] = lower;
    }
    if (lower < 0.0) a.proved = false;
  }
  for (size_t k = 0; k < cs_.size(); ++k) {
    if (cs_[k].id.kind == ConclusionId::kPair) a.margin = std::min(a.margin, lowers[k]);
    if (lowers[k] < a.worst) {
      a.worst = lowers[k];
      a.worst_index = static_cast<int>(k);
    }
  }
  return a;
}

void LeafAnalyser::EnsureCentre(const Box& box, const Point& centre) {
  if (centre_done_) return;
  engine_->RunPoint(centre, box.cases);
  pcs_ = engine_->point.conclusions();
  pgaps_ = engine_->point.gaps();
  centre_done_ = true;
}

// Hypotheses by mean-value form: prune where some g > 0 on the whole box.
bool LeafAnalyser::PrunedByMeanValue(const Box& box, const Point& centre) {
  for (size_t i = 0; i < gaps_.size(); ++i) {
    const IntervalJet& g = gaps_[i];
    if (g.upper() < 0.0 || !g.smooth()) continue;
    EnsureCentre(box, centre);
    if (pgaps_.size() != gaps_.size()) break;
    if (MeanValueLower(g, pgaps_[i], box.x, centre, n_) > 0.0) return true;
  }
  return false;
}

std::vector<double> LeafAnalyser::CheapLowerBounds(const Box& box, const Point& centre) {
  std::vector<double> lowers(cs_.size());
  for (size_t k = 0; k < cs_.size(); ++k) {
    const IntervalJet& c = cs_[k].value;
    double lower = c.lower();
    if (lower < 0.0 && c.smooth() && cs_[k].id.kind != ConclusionId::kIndeterminate) {
      EnsureCentre(box, centre);
      if (pcs_.size() == cs_.size() && pcs_[k].id == cs_[k].id && pgaps_.size() == gaps_.size()) {
        lower = BestFirstOrderBound(c, pcs_[k].value, gaps_, pgaps_, box.x, centre, n_, true).lower;
      }
    }
    lowers[k] = lower;
  }
  return lowers;
}

double LeafAnalyser::ThoroughLowerBound(const Box& box, const Point& centre, size_t k,
                                        double lower) {
  const ConclusionId id = cs_[k].id;
  EnsureCentre(box, centre);
  const Evaluated here{&cs_, &gaps_, &pcs_, &pgaps_};
  lower = std::max(lower, BoundOn(box, id, 0.0, 0, 0, &here));
  if (cs_[k].value.smooth()) {
    for (size_t i = 0; lower < 0.0 && i < gaps_.size(); ++i)
      if (gaps_[i].upper() >= 0.0) lower = std::max(lower, BoundOn(box, id, -1.0, i, 0, &here));
  }
  if (lower < 0.0 && m_ > 0) lower = std::max(lower, FreeBound(box, id));
  return lower;
}

// Lower bound over `box` of h = c_id + λ g_gap (λ = 0: the conclusion alone; λ > 0: its
// Lagrangian relaxation with the hypothesis g ≤ 0, valid where the hypotheses hold; λ < 0:
// AutomaticMultiplier), by the natural extension, the mean-value form, and the monotonicity
// test: where ∂h/∂x_i has a fixed sign on the box, the minimum over the box lies on a face,
// bounded recursively. `at` is the evaluation of the box itself when the caller has it (the
// jet, and at the centre the point evaluation), so that the first level does not evaluate it
// again.
double LeafAnalyser::BoundOn(const Box& box, const ConclusionId& id, double lambda, size_t gap,
                             int depth, const Evaluated* at) {
  if (at == nullptr) {
    engine_->RunJet(box);
    if (engine_->jet.indeterminate) return -kInf;
  }
  const std::vector<IntervalJet>& jet_gaps = at ? *at->gaps : engine_->jet.gaps();
  const IntervalJet* c = FindConclusion(at ? *at->conclusions : engine_->jet.conclusions(), id);
  if (c == nullptr) return -kInf;
  IntervalJet h = *c;
  const double requested = lambda;
  if (lambda < 0.0) {
    if (gap >= jet_gaps.size()) return -kInf;
    lambda = AutomaticMultiplier(box, *c, jet_gaps[gap]);
  }
  if (lambda > 0.0) {
    if (gap >= jet_gaps.size()) return -kInf;
    h = h + IntervalJet(lambda) * jet_gaps[gap];
  }
  double lower = h.lower();
  if (lower >= 0.0) return lower;
  if (h.smooth()) {
    const Point centre = CentreOf(box, n_);
    if (at == nullptr || at->centre_conclusions == nullptr) engine_->RunPoint(centre, box.cases);
    const auto& point_conclusions =
        at && at->centre_conclusions ? *at->centre_conclusions : engine_->point.conclusions();
    const auto& point_gaps = at && at->centre_gaps ? *at->centre_gaps : engine_->point.gaps();
    const Conclusion<Interval>* pc = FindPointConclusion(point_conclusions, id);
    if (pc == nullptr) return lower;
    Interval hc = pc->value;
    if (lambda > 0.0) {
      if (gap >= point_gaps.size()) return lower;
      hc = hc + Interval(lambda) * point_gaps[gap];
    }
    lower = std::max(lower, MeanValueLower(h, hc, box.x, centre, n_));
  }
  if (lower >= 0.0 || depth >= 3) return lower;
  return std::max(lower, BoundOnMonotoneFace(box, h, id, requested, gap, depth));
}

// The λ ≥ 0 that best cancels the first-order variation of c along g over the box (least
// squares on gradient midpoints, weighted by widths).
double LeafAnalyser::AutomaticMultiplier(const Box& box, const IntervalJet& c,
                                         const IntervalJet& g) const {
  double num = 0.0, den = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double w = box.x[static_cast<size_t>(i)].upper() - box.x[static_cast<size_t>(i)].lower();
    const double gc = i < c.dims() ? c.grad(i).mid() : 0.0;
    const double gg = i < g.dims() ? g.grad(i).mid() : 0.0;
    num += gc * gg * w * w;
    den += gg * gg * w * w;
  }
  return den > 0.0 && std::isfinite(num) ? std::max(0.0, -num / den) : 0.0;
}

// BoundOn on the face of the box where h is smallest along every dimension in which it is
// monotone; −∞ when it is monotone in none.
double LeafAnalyser::BoundOnMonotoneFace(const Box& box, const IntervalJet& h,
                                         const ConclusionId& id, double requested, size_t gap,
                                         int depth) {
  Box face = box;
  bool reduced = false;
  for (int i = 0; i < n_; ++i) {
    const Interval& x = box.x[static_cast<size_t>(i)];
    if (x.IsPoint()) continue;
    const int sign = mono_.Sign(h, i);
    if (sign > 0) {
      face.x[static_cast<size_t>(i)] = Interval(x.lower());
      reduced = true;
    } else if (sign < 0) {
      face.x[static_cast<size_t>(i)] = Interval(x.upper());
      reduced = true;
    }
  }
  if (!reduced) return -kInf;
  return BoundOn(face, id, requested, gap, depth + 1, nullptr);
}

// Lower bound with the last control as a free variable over its range (mean-value form in
// (σ0, θ_<m−1, u_{m−1})): loses the link between u and σ but cancels u where the conclusion
// depends on it only through a difference (e.g. F_A's two sides).
double LeafAnalyser::FreeBound(const Box& box, const ConclusionId& id) {
  engine_->RunJetFree(box);
  if (engine_->jet.indeterminate) return -kInf;
  const IntervalJet* c = FindConclusion(engine_->jet.conclusions(), id);
  if (c == nullptr) return -kInf;
  const IntervalJet h = *c;
  const Interval range = engine_->jet.last_u_range;
  double lower = h.lower();
  if (lower >= 0.0 || !h.smooth() || !std::isfinite(range.lower()) || !std::isfinite(range.upper()))
    return lower;
  const Point centre = CentreOf(box, n_);
  const double u_mid = range.mid();
  engine_->RunPoint(centre, box.cases, u_mid);
  const Conclusion<Interval>* pc = FindPointConclusion(engine_->point.conclusions(), id);
  if (pc == nullptr) return lower;
  Interval acc = pc->value;
  const int num_state = mono_.num_state;
  for (int i = 0; i < n_ && i < h.dims(); ++i) {
    const Interval& x = box.x[static_cast<size_t>(i)];
    if (i >= num_state + m_ - 1 || x.IsPoint()) continue;  // θ_{m−1} is replaced by u
    acc = acc + h.grad(i) * (x - Interval(centre[static_cast<size_t>(i)]));
  }
  const int seed = n_ + m_ - 1;
  if (seed < h.dims()) acc = acc + h.grad(seed) * (range - Interval(u_mid));
  return std::max(lower, acc.lower());
}

}  // namespace ccert::reachability::internal
