#include "reachability/internal/exact_decision.h"

#include <cmath>
#include <vector>

#include "reachability/internal/exact_form.h"
#include "reachability/internal/exact_lp.h"

namespace ccert::reachability::internal {
namespace {

// Bounds the enumeration: each undecided min, max, abs or floor doubles the branches.
constexpr int kMaxBranches = 64;
// Hypotheses beyond these many (the ones whose enclosure reaches above 0, in path order)
// are left out: dropping a hypothesis only makes the claim stronger.
constexpr size_t kMaxHypotheses = 12;

// The columns φ(v) g(v) over the vertices v for each hypothesis g and each multiplier basis
// function φ: 1, and x_i − lower_i and upper_i − x_i for each variable x_i that g does not
// read. A combination with coefficients ≥ 0 is a multiplier μ(x) ≥ 0 on the box (every affine
// function ≥ 0 on a box is one), and μ g stays multilinear because g does not read x_i.
std::vector<std::vector<mpq_class>> MultiplierColumns(
    const std::vector<const Multilinear*>& hyps,
    const std::vector<std::vector<mpq_class>>& vertices, const std::vector<mpq_class>& lower,
    const std::vector<mpq_class>& upper) {
  std::vector<std::vector<mpq_class>> columns;
  for (const Multilinear* g : hyps) {
    std::uint32_t support = 0;
    for (const auto& t : g->terms()) support |= t.mask;
    std::vector<mpq_class> g_at;
    for (const auto& v : vertices) g_at.push_back(g->At(v));
    columns.push_back(g_at);
    for (size_t i = 0; i < lower.size(); ++i) {
      if (lower[i] == upper[i] || ((support >> i) & 1u)) continue;
      std::vector<mpq_class> up, down;
      for (size_t k = 0; k < vertices.size(); ++k) {
        up.push_back((vertices[k][i] - lower[i]) * g_at[k]);
        down.push_back((upper[i] - vertices[k][i]) * g_at[k]);
      }
      columns.push_back(std::move(up));
      columns.push_back(std::move(down));
    }
  }
  return columns;
}

}  // namespace

struct ExactDecider::Impl {
  explicit Impl(const Engine& engine)
      : n(engine.n), eval(*engine.set_of_rows, *engine.joint_system, engine.path_steps) {}
  int n;
  PathEvaluator<ExactForm> eval;
};

ExactDecider::ExactDecider(const Engine& engine) : impl_(std::make_unique<Impl>(engine)) {}
ExactDecider::~ExactDecider() = default;

ExactDecision ExactDecider::Decide(const Box& box) {
  ExactDecision d;
  const int n = impl_->n;
  std::vector<mpq_class> lower, upper;
  ExactForm vars[kMaxJetDims];
  for (int i = 0; i < n; ++i) {
    const Interval& x = box.x[static_cast<size_t>(i)];
    if (!std::isfinite(x.lower()) || !std::isfinite(x.upper())) {
      d.why = "an unbounded box";
      return d;
    }
    lower.emplace_back(x.lower());
    upper.emplace_back(x.upper());
    vars[i] = ExactForm::Variable(x, i);
  }
  BranchChoices choices(lower, upper);
  const ScopedBranchChoices scope(&choices);
  const auto& vertices = choices.vertices();
  PathEvaluator<ExactForm>& eval = impl_->eval;
  do {
    if (++d.branches > kMaxBranches) {
      d.why = "more than " + std::to_string(kMaxBranches) + " branches";
      return d;
    }
    choices.BeginRun();
    eval.Run(vars, box.cases);
    if (eval.indeterminate) {
      d.why = "the control map could not be formed";
      return d;
    }
    if (eval.pruned) continue;
    // The branch's hypotheses g ≤ 0 with a polynomial; a branch where one certainly fails
    // holds no point.
    std::vector<const Multilinear*> hyps;
    bool empty = false;
    const auto add = [&](const ExactForm& g) {
      if (g.lower() > 0.0) empty = true;
      if (g.upper() <= 0.0 || !g.polynomial() || hyps.size() >= kMaxHypotheses) return;
      mpq_class lo, hi;
      choices.Range(*g.polynomial(), &lo, &hi);
      if (lo > 0) empty = true;
      if (hi > 0) hyps.push_back(&*g.polynomial());
    };
    for (const ExactForm& g : eval.gaps()) add(g);
    for (const ExactForm& g : choices.hypotheses()) add(g);
    if (empty) continue;
    const std::vector<std::vector<mpq_class>> g_at =
        MultiplierColumns(hyps, vertices, lower, upper);
    for (const Conclusion<ExactForm>& c : eval.conclusions()) {
      if (c.id.kind == ConclusionId::kIndeterminate) {
        d.why = "a row's coefficient of undecided sign";
        return d;
      }
      if (c.value.lower() >= 0.0) continue;
      if (!c.value.polynomial()) {
        d.why = "a conclusion that is not multilinear on the box";
        return d;
      }
      std::vector<mpq_class> c_at;
      for (const auto& v : vertices) c_at.push_back(c.value.polynomial()->At(v));
      std::vector<mpq_class> mu;
      if (!FindNonNegativeMultipliers(c_at, g_at, &mu)) {
        d.why = "a conclusion negative at a vertex under every multiplier";
        return d;
      }
    }
  } while (choices.Advance());
  d.proved = true;
  return d;
}

}  // namespace ccert::reachability::internal
