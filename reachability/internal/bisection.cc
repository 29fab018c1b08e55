#include "reachability/internal/bisection.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "reachability/internal/first_order_bounds.h"

namespace ccert::reachability::internal {

std::pair<Box, Box> Halves(const Box& box, int i) {
  const Interval& x = box.x[static_cast<size_t>(i)];
  const double mid = x.mid();
  std::pair<Box, Box> h{box, box};
  h.first.x[static_cast<size_t>(i)] = Interval(x.lower(), mid);
  h.second.x[static_cast<size_t>(i)] = Interval(mid, x.upper());
  h.first.depth = h.second.depth = box.depth + 1;
  return h;
}

Bisection::Bisection(Engine* engine, LeafAnalyser* analyser, const Box& root)
    : engine_(engine),
      analyser_(analyser),
      n_(engine->n),
      num_state_(engine->jet.num_state_vars()),
      root_(root.x) {
  for (int i = 0; i < n_; ++i) {
    const Interval& x = root.x[static_cast<size_t>(i)];
    min_width_[static_cast<size_t>(i)] =
        std::max(x.width() * std::ldexp(1.0, -42), 1e-15 * std::max(1.0, std::fabs(x.mid())));
  }
}

// Where the bound of the failing conclusion loses most (SplitGradient); when it is not
// smooth, the dimension whose halving improves its worst lower bound most.
int Bisection::Choose(const Box& box, const ConclusionId& failing_id, const IntervalJet* failing,
                      double worst) {
  int split = -1;
  if (failing != nullptr && failing->smooth()) split = ByVariation(box, failing_id, *failing);
  if (split < 0) split = ByTrialHalves(box, worst);
  return split;
}

int Bisection::ByVariation(const Box& box, const ConclusionId& failing_id,
                           const IntervalJet& failing) {
  const Coords variation = SplitGradient(box, failing_id, failing);
  int split = -1;
  double best = -kInf;
  for (int i = 0; i < n_; ++i) {
    if (!Splittable(box, i)) continue;
    const Interval& x = box.x[static_cast<size_t>(i)];
    const Interval& g = variation[static_cast<size_t>(i)];
    if (i >= num_state_) {
      // Never cut a θ in which the failing conclusion is monotone: the monotonicity test
      // reduces it to a face (u = L or u = U) exactly.
      const Interval& gm = analyser_->monotonicity().Grad(failing, i);
      if (gm.lower() >= 0.0 || gm.upper() <= 0.0) continue;
    }
    const double score =
        std::max(std::fabs(g.lower()), std::fabs(g.upper())) * (x.upper() - x.lower());
    if (score > best) {
      best = score;
      split = i;
    }
  }
  return best <= 0.0 ? -1 : split;
}

// The gradient that decides where a failing box is cut. The bound that fails is, at its
// best, the mean-value form of the conclusion on the face of the θ in which it is monotone,
// relaxed with a hypothesis: its error is Σ_i mag(∂_i(c + λ g))·w_i/2, so cutting the
// dimension with the largest term helps it most. The raw gradient of c would over-weight a
// dimension whose variation the relaxation cancels (q̇ along a braking curve).
Coords Bisection::SplitGradient(const Box& box, const ConclusionId& id, const IntervalJet& c_box) {
  Coords out_grad{};
  for (int i = 0; i < n_; ++i)
    out_grad[static_cast<size_t>(i)] = i < c_box.dims() ? c_box.grad(i) : Interval(0.0);
  Box face = box;
  for (int i = num_state_; i < n_; ++i) {
    const int sign = analyser_->monotonicity().Sign(c_box, i);
    const Interval& x = box.x[static_cast<size_t>(i)];
    if (sign != 0) face.x[static_cast<size_t>(i)] = Interval(sign > 0 ? x.lower() : x.upper());
  }
  engine_->RunJet(face);
  if (engine_->jet.indeterminate) return out_grad;
  const IntervalJet* c = FindConclusion(engine_->jet.conclusions(), id);
  if (c == nullptr || !c->smooth()) return out_grad;
  const Point centre = CentreOf(face, n_);
  engine_->RunPoint(centre, face.cases);
  const Conclusion<Interval>* pc = FindPointConclusion(engine_->point.conclusions(), id);
  const auto& jet_gaps = engine_->jet.gaps();
  const auto& point_gaps = engine_->point.gaps();
  if (pc == nullptr || point_gaps.size() != jet_gaps.size()) return out_grad;
  const FirstOrderBound best =
      BestFirstOrderBound(*c, pc->value, jet_gaps, point_gaps, face.x, centre, n_, false);
  const IntervalJet* gap = best.gap >= 0 ? &jet_gaps[static_cast<size_t>(best.gap)] : nullptr;
  for (int i = 0; i < num_state_; ++i) {
    Interval g = i < c->dims() ? c->grad(i) : Interval(0.0);
    if (gap != nullptr && i < gap->dims()) g = g + Interval(best.lambda) * gap->grad(i);
    out_grad[static_cast<size_t>(i)] = g;
  }
  return out_grad;
}

int Bisection::ByTrialHalves(const Box& box, double worst) {
  double state_rel = 0.0;  // largest relative width of a splittable state dimension
  for (int i = 0; i < num_state_; ++i)
    if (Splittable(box, i))
      state_rel = std::max(
          state_rel, box.x[static_cast<size_t>(i)].width() / root_[static_cast<size_t>(i)].width());
  // Without gradient information, cut the state first: the controls θ are reduced to faces
  // by the monotonicity test wherever the conclusions are monotone in u. A θ is tried as
  // well when no cut of the state improves the box's worst bound: where the conclusion is
  // not smooth in the state (a square root at 0), the state can be cut for ever while one
  // cut of θ settles both halves.
  const auto defer_control = [&](int i) {
    return i >= num_state_ && state_rel * 1024.0 >= box.x[static_cast<size_t>(i)].width();
  };
  // A cut improves the box when its halves' score (their summed deficit plus the tie-break
  // by relative width, at most 1e-12) beats twice the box's own deficit by 1 %. For a
  // worst bound below ~1e-12 in size the tie-break alone can pass this test.
  const double threshold = std::isfinite(worst) ? 2.0 * worst * (1.0 - kImprovement) : -1e300;
  const auto improves = [&](const TrialChoice& c) { return c.split >= 0 && c.score > threshold; };
  TrialChoice choice = TrialCuts(box, [&](int i) { return !defer_control(i); });
  if (!improves(choice)) {
    const TrialChoice controls = TrialCuts(box, defer_control);
    if (choice.split < 0 || (improves(controls) && controls.score > choice.score))
      choice = controls;
  }
  return choice.split;
}

Bisection::TrialChoice Bisection::TrialCuts(const Box& box,
                                            const std::function<bool(int)>& candidate) {
  TrialChoice choice;
  for (int i = 0; i < n_; ++i) {
    if (!Splittable(box, i) || !candidate(i)) continue;
    const auto [lo_half, hi_half] = Halves(box, i);
    const Analysis al = analyser_->Analyse(lo_half, false);
    const Analysis ah = analyser_->Analyse(hi_half, false);
    // The score is the sum of the halves' deficits (a settled half counts 0, one that could
    // not be bounded −1e300): a cut that settles one half beats one that improves both a
    // little, which at a kink no cut of that dimension removes repeats for ever.
    const auto deficit = [](const Analysis& h) {
      if (h.pruned || h.proved) return 0.0;
      return std::isfinite(h.worst) ? std::min(h.worst, 0.0) : -1e300;
    };
    const double w0 = root_[static_cast<size_t>(i)].width();
    const double score =
        deficit(al) + deficit(ah) + 1e-12 * (box.x[static_cast<size_t>(i)].width() / w0);
    if (score > choice.score) {
      choice.score = score;
      choice.split = i;
    }
  }
  return choice;
}

}  // namespace ccert::reachability::internal
