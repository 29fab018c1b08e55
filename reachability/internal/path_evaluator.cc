#include "reachability/internal/path_evaluator.h"

#include <bit>

namespace ccert::reachability::internal {

std::vector<int> StaticSides(const constraints::ConstraintSet& set, const JointSystem& system) {
  std::vector<int> sides;
  for (int r : system.rows) {
    const constraints::RowProgram& p = set.row_programs()[static_cast<size_t>(r)];
    int side = 0;
    bool is_static = p.guard.size == 0;
    for (int c = p.coefficient_begin; c < p.coefficient_end; ++c) {
      const constraints::RowCoefficient& co = set.coefficients()[static_cast<size_t>(c)];
      if (co.joint != system.joint) continue;
      if (!co.is_constant) is_static = false;
      side = co.value > 0.0 ? 1 : co.value < 0.0 ? -1 : 0;
    }
    sides.push_back(is_static ? side : 2);
  }
  return sides;
}

Engine::Engine(const constraints::ConstraintSet& set, const JointSystem& system, int m)
    : jet(set, system, m),
      point(set, system, m),
      set_of_rows(&set),
      joint_system(&system),
      path_steps(m) {
  n = jet.num_state_vars() + m;
}

void Engine::RunJet(const Box& box) {
  if (jet_valid_ && jet_free_ == jet.free_last && box.cases == jet_cases_ && SameBox(box)) return;
  IntervalJet vars[kMaxJetDims];
  for (int i = 0; i < n; ++i) {
    const Interval& x = box.x[static_cast<size_t>(i)];
    vars[i] = x.IsPoint() ? IntervalJet::Constant(x) : IntervalJet::Variable(x, i);
  }
  jet.Run(vars, box.cases);
  jet_valid_ = true;
  jet_free_ = jet.free_last;
  jet_cases_ = box.cases;
  for (int i = 0; i < n; ++i) jet_box_[static_cast<size_t>(i)] = box.x[static_cast<size_t>(i)];
}

void Engine::RunPoint(const Point& p, const Cases& cases, double last_u) {
  Interval vars[kMaxJetDims];
  for (int i = 0; i < n; ++i) vars[i] = Interval(p[static_cast<size_t>(i)]);
  point.fixed_last_u = last_u;
  point.Run(vars, cases);
  point.fixed_last_u = std::numeric_limits<double>::quiet_NaN();
}

void Engine::RunJetFree(const Box& box) {
  jet.free_last = true;
  RunJet(box);
  jet.free_last = false;
}

bool Engine::SameBox(const Box& box) const {
  for (int i = 0; i < n; ++i) {
    const Interval& a = box.x[static_cast<size_t>(i)];
    const Interval& b = jet_box_[static_cast<size_t>(i)];
    // Bitwise, so that −0 and +0 are not taken for the same bound.
    if (std::bit_cast<std::uint64_t>(a.lower()) != std::bit_cast<std::uint64_t>(b.lower()) ||
        std::bit_cast<std::uint64_t>(a.upper()) != std::bit_cast<std::uint64_t>(b.upper()))
      return false;
  }
  return true;
}

Point CentreOf(const Box& box, int n) {
  Point c{};
  for (int i = 0; i < n; ++i) c[static_cast<size_t>(i)] = box.x[static_cast<size_t>(i)].mid();
  return c;
}

const IntervalJet* FindConclusion(const std::vector<Conclusion<IntervalJet>>& cs,
                                  const ConclusionId& id) {
  for (const auto& c : cs)
    if (c.id == id) return &c.value;
  return nullptr;
}

const Conclusion<Interval>* FindPointConclusion(const std::vector<Conclusion<Interval>>& cs,
                                                const ConclusionId& id) {
  const Conclusion<Interval>* found = nullptr;
  for (const auto& x : cs)
    if (x.id == id) found = &x;
  return found;
}

}  // namespace ccert::reachability::internal
