// CGAL's LP solver (QP_solver, exact type Gmpzf: exact for double input) on a u ≤ b with
// free variables; every verdict is re-checked in GMP rationals before it is returned.
#include "reachability/internal/exact_lp.h"

#include <CGAL/Gmpq.h>
#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ccert::reachability::internal {
namespace {

using Et = CGAL::Gmpzf;
using Program = CGAL::Quadratic_program<double>;
using Solution = CGAL::Quadratic_program_solution<Et>;

mpq_class ToRational(const Et& value) {
  mpz_class mantissa(value.man());
  mpq_class q(mantissa);
  const long exponent = value.exp();
  if (exponent >= 0) {
    mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(exponent));
  } else {
    mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(-exponent));
  }
  return q;
}

// The rows of `system` listed in `subset`, exactly as rationals (mpq_class(double) is exact).
struct RationalRows {
  int n = 0;
  std::vector<mpq_class> a;  // subset.size() × n
  std::vector<mpq_class> b;
};

RationalRows Rationalise(const ExactSystem& system, const std::vector<int>& subset) {
  RationalRows rows;
  rows.n = system.num_joints;
  const size_t n = static_cast<size_t>(rows.n);
  for (int i : subset) {
    for (size_t j = 0; j < n; ++j) rows.a.emplace_back(system.a[static_cast<size_t>(i) * n + j]);
    rows.b.emplace_back(system.b[static_cast<size_t>(i)]);
  }
  return rows;
}

struct Feasibility {
  bool feasible = false;
  std::vector<mpq_class> lambda;  // when infeasible: per row of the subset, Σλ = 1
};

// The rows `subset` of `system` as a program over free variables, a u ≤ b (no objective).
Program SubsetProgram(const ExactSystem& system, const std::vector<int>& subset) {
  const size_t nn = static_cast<size_t>(system.num_joints);
  Program lp(CGAL::SMALLER, false, 0.0, false, 0.0);
  for (size_t r = 0; r < subset.size(); ++r) {
    const size_t i = static_cast<size_t>(subset[r]);
    for (size_t j = 0; j < nn; ++j) {
      const double v = system.a[i * nn + j];
      if (v != 0.0) lp.set_a(static_cast<int>(j), static_cast<int>(r), v);
    }
    lp.set_b(static_cast<int>(r), system.b[i]);
  }
  return lp;
}

// Exact feasibility of the rows `subset` of `system` (all b finite).
Feasibility SolveFeasibility(const ExactSystem& system, const std::vector<int>& subset,
                             int* solves) {
  const int n = system.num_joints;
  const size_t nn = static_cast<size_t>(n);
  Program lp = SubsetProgram(system, subset);
  // Make the program's size explicit even where trailing columns are all zero.
  lp.set_c(n - 1, 0.0);
  ++*solves;
  const Solution s = CGAL::solve_linear_program(lp, Et());
  const RationalRows rows = Rationalise(system, subset);
  Feasibility out;
  if (s.is_infeasible()) {
    std::vector<mpq_class> lambda;
    for (auto it = s.infeasibility_certificate_begin(); it != s.infeasibility_certificate_end();
         ++it)
      lambda.push_back(ToRational(*it));
    lambda.resize(subset.size());
    mpq_class sum = 0;
    for (const mpq_class& l : lambda) sum += l;
    if (sgn(sum) == 0) throw std::logic_error("exact LP: empty infeasibility certificate");
    for (mpq_class& l : lambda) l /= sum;
    // Re-check Farkas: λ ≥ 0, Σλ a = 0, Σλ b < 0.
    mpq_class lb = 0;
    for (size_t r = 0; r < subset.size(); ++r) {
      if (sgn(lambda[r]) < 0) throw std::logic_error("exact LP: negative Farkas multiplier");
      lb += lambda[r] * rows.b[r];
    }
    for (size_t j = 0; j < nn; ++j) {
      mpq_class la = 0;
      for (size_t r = 0; r < subset.size(); ++r) la += lambda[r] * rows.a[r * nn + j];
      if (sgn(la) != 0) throw std::logic_error("exact LP: Farkas combination of a is not 0");
    }
    if (sgn(lb) >= 0) throw std::logic_error("exact LP: Farkas combination of b is not < 0");
    out.lambda = std::move(lambda);
    return out;
  }
  if (!s.is_optimal()) throw std::logic_error("exact LP: feasibility program not optimal");
  // Re-check the point: every row holds exactly.
  const mpq_class denominator = ToRational(s.variables_common_denominator());
  std::vector<mpq_class> u;
  for (auto it = s.variable_numerators_begin(); it != s.variable_numerators_end(); ++it)
    u.push_back(ToRational(*it) / denominator);
  u.resize(nn);
  for (size_t r = 0; r < subset.size(); ++r) {
    mpq_class lhs = 0;
    for (size_t j = 0; j < nn; ++j) lhs += rows.a[r * nn + j] * u[j];
    if (lhs > rows.b[r]) throw std::logic_error("exact LP: solution violates a row");
  }
  out.feasible = true;
  return out;
}

// max r s.t. a_i u + ‖a_i‖∞ r ≤ b_i, r ≤ 1, on a feasible system: r* > 0 iff the set has an
// interior point (the sign does not depend on the positive weights, and ‖a‖∞ is an exact
// double). Rows with a = 0 (and b ≥ 0) were removed by the caller. Returns whether r* > 0
// and the maximiser u* (a point of the set).
bool HasInterior(const ExactSystem& system, const std::vector<int>& subset, int* solves,
                 std::vector<mpq_class>* point) {
  const int n = system.num_joints;
  const size_t nn = static_cast<size_t>(n);
  Program lp(CGAL::SMALLER, false, 0.0, false, 0.0);
  for (size_t r = 0; r < subset.size(); ++r) {
    const size_t i = static_cast<size_t>(subset[r]);
    double weight = 0.0;
    for (size_t j = 0; j < nn; ++j) {
      const double v = system.a[i * nn + j];
      weight = std::max(weight, std::abs(v));
      if (v != 0.0) lp.set_a(static_cast<int>(j), static_cast<int>(r), v);
    }
    lp.set_a(n, static_cast<int>(r), weight);
    lp.set_b(static_cast<int>(r), system.b[i]);
  }
  lp.set_u(n, true, 1.0);
  lp.set_c(n, -1.0);  // minimise −r
  ++*solves;
  const Solution s = CGAL::solve_linear_program(lp, Et());
  if (!s.is_optimal()) throw std::logic_error("exact LP: margin program not optimal");
  const mpq_class denominator = ToRational(s.variables_common_denominator());
  point->clear();
  for (auto it = s.variable_numerators_begin(); it != s.variable_numerators_end(); ++it)
    point->push_back(ToRational(*it) / denominator);
  point->resize(nn + 1);
  const mpq_class r = point->back();
  point->pop_back();
  return sgn(r) > 0;
}

// Whether a_row·u = b_row on the whole (feasible) set: min a_row·u over the set equals b_row.
bool IsImplicitEquality(const ExactSystem& system, const std::vector<int>& subset, int row,
                        int* solves) {
  const size_t nn = static_cast<size_t>(system.num_joints);
  Program lp = SubsetProgram(system, subset);
  const size_t k = static_cast<size_t>(row);
  for (size_t j = 0; j < nn; ++j) lp.set_c(static_cast<int>(j), system.a[k * nn + j]);
  ++*solves;
  const Solution s = CGAL::solve_linear_program(lp, Et());
  if (s.is_unbounded()) return false;
  if (!s.is_optimal()) throw std::logic_error("exact LP: slack program not optimal");
  const auto objective = s.objective_value();
  const mpq_class value = ToRational(objective.numerator()) / ToRational(objective.denominator());
  if (value > mpq_class(system.b[k])) throw std::logic_error("exact LP: slack below zero");
  return value == mpq_class(system.b[k]);
}

// Rank of the rows `rows` of a, by exact Gaussian elimination.
int Rank(const ExactSystem& system, const std::vector<int>& rows) {
  const size_t nn = static_cast<size_t>(system.num_joints);
  std::vector<std::vector<mpq_class>> m;
  for (int i : rows) {
    std::vector<mpq_class> row;
    for (size_t j = 0; j < nn; ++j) row.emplace_back(system.a[static_cast<size_t>(i) * nn + j]);
    m.push_back(std::move(row));
  }
  int rank = 0;
  for (size_t c = 0; c < nn && static_cast<size_t>(rank) < m.size(); ++c) {
    size_t pivot = static_cast<size_t>(rank);
    while (pivot < m.size() && sgn(m[pivot][c]) == 0) ++pivot;
    if (pivot == m.size()) continue;
    std::swap(m[pivot], m[static_cast<size_t>(rank)]);
    const std::vector<mpq_class>& top = m[static_cast<size_t>(rank)];
    for (size_t r = static_cast<size_t>(rank) + 1; r < m.size(); ++r) {
      if (sgn(m[r][c]) == 0) continue;
      const mpq_class f = m[r][c] / top[c];
      for (size_t j = c; j < nn; ++j) m[r][j] -= f * top[j];
    }
    ++rank;
  }
  return rank;
}

}  // namespace

ExactLpResult SolveExact(const ExactSystem& system) {
  ExactLpResult result;
  const size_t nn = static_cast<size_t>(system.num_joints);
  const int m = static_cast<int>(system.members.size());
  std::vector<int> subset;
  for (int i = 0; i < m; ++i) {
    const double* a = system.a.data() + static_cast<size_t>(i) * nn;
    const bool zero = std::all_of(a, a + nn, [](double v) { return v == 0.0; });
    const double b = system.b[static_cast<size_t>(i)];
    if (b == -std::numeric_limits<double>::infinity() || (zero && b < 0.0)) {
      // Infeasible on its own: a u ≤ −∞, or 0 ≤ b < 0 (λ = 1 certifies the latter).
      result.empty = true;
      result.shape = ExactShape::kEmpty;
      ConflictMember member = system.members[static_cast<size_t>(i)];
      member.multiplier = mpq_class(1).get_str();  // (= "1" trips GCC 12's -Wrestrict bug)
      result.conflict.push_back(std::move(member));
      return result;
    }
    if (!zero) subset.push_back(i);
  }
  Feasibility f = SolveFeasibility(system, subset, &result.exact_solves);
  if (f.feasible) {
    result.empty = false;
    std::vector<mpq_class> point;
    if (HasInterior(system, subset, &result.exact_solves, &point)) {
      result.shape = ExactShape::kFullDimensional;
      result.dimension = system.num_joints;
      return result;
    }
    // No interior: the implicit equalities are among the rows tight at `point`; the affine
    // hull has dimension n − rank(implicit equalities).
    result.shape = ExactShape::kNoInterior;
    std::vector<int> equalities;
    for (int i : subset) {
      mpq_class lhs = 0;
      for (size_t j = 0; j < nn; ++j)
        lhs += mpq_class(system.a[static_cast<size_t>(i) * nn + j]) * point[j];
      const mpq_class b(system.b[static_cast<size_t>(i)]);
      if (lhs > b) throw std::logic_error("exact LP: margin solution violates a row");
      if (lhs == b && IsImplicitEquality(system, subset, i, &result.exact_solves))
        equalities.push_back(i);
    }
    result.dimension = system.num_joints - Rank(system, equalities);
    if (result.dimension == system.num_joints)
      throw std::logic_error("exact LP: no interior but no implicit equality");
    return result;
  }
  // Deletion filter on the Farkas support: a member whose removal leaves an infeasible
  // system goes (and the set shrinks to the new certificate's support); one whose removal
  // makes it feasible is needed. Each member is tested at most once, so this costs at most
  // |support| exact solves; the result is irreducible because a subset of a feasible system
  // is feasible.
  auto support = [](const std::vector<int>& rows, const std::vector<mpq_class>& lambda) {
    std::vector<int> kept;
    for (size_t r = 0; r < rows.size(); ++r)
      if (sgn(lambda[r]) > 0) kept.push_back(rows[r]);
    return kept;
  };
  std::vector<int> current = support(subset, f.lambda);
  std::vector<mpq_class> lambda;
  for (size_t r = 0; r < subset.size(); ++r)
    if (sgn(f.lambda[r]) > 0) lambda.push_back(f.lambda[r]);
  std::vector<int> needed;
  for (;;) {
    auto untested = std::find_if(current.begin(), current.end(), [&](int i) {
      return std::find(needed.begin(), needed.end(), i) == needed.end();
    });
    if (untested == current.end()) break;
    const int candidate = *untested;
    if (current.size() == 1) {
      needed.push_back(candidate);  // the empty system is feasible
      continue;
    }
    std::vector<int> without;
    for (int i : current)
      if (i != candidate) without.push_back(i);
    Feasibility g = SolveFeasibility(system, without, &result.exact_solves);
    if (g.feasible) {
      needed.push_back(candidate);
    } else {
      current = support(without, g.lambda);
      lambda.clear();
      for (size_t r = 0; r < without.size(); ++r)
        if (sgn(g.lambda[r]) > 0) lambda.push_back(g.lambda[r]);
    }
  }
  result.empty = true;
  result.shape = ExactShape::kEmpty;
  for (size_t r = 0; r < current.size(); ++r) {
    ConflictMember member = system.members[static_cast<size_t>(current[r])];
    member.multiplier = lambda[r].get_str();
    result.conflict.push_back(std::move(member));
  }
  return result;
}

bool FindNonNegativeMultipliers(const std::vector<mpq_class>& c,
                                const std::vector<std::vector<mpq_class>>& g,
                                std::vector<mpq_class>* mu) {
  const size_t vertices = c.size(), h = g.size();
  const auto holds = [&](const std::vector<mpq_class>& m) {
    for (size_t v = 0; v < vertices; ++v) {
      mpq_class sum = c[v];
      for (size_t j = 0; j < h; ++j) sum += m[j] * g[j][v];
      if (sum < 0) return false;
    }
    return true;
  };
  mu->assign(h, mpq_class(0));
  if (holds(*mu)) return true;
  if (h == 0) return false;
  // One column alone: the multipliers λ ≥ 0 with c + λ g ≥ 0 form an interval, computed in
  // closed form (most systems here are settled so, far cheaper than the LP).
  for (size_t j = 0; j < h; ++j) {
    mpq_class lo = 0, hi;
    bool bounded = false, ok = true;
    for (size_t v = 0; v < vertices && ok; ++v) {
      const mpq_class& gv = g[j][v];
      if (gv > 0) {
        const mpq_class need = -c[v] / gv;
        if (need > lo) lo = need;
      } else if (gv < 0) {
        const mpq_class allow = c[v] / -gv;
        if (!bounded || allow < hi) hi = allow;
        bounded = true;
      } else if (c[v] < 0) {
        ok = false;
      }
    }
    if (!ok || (bounded && hi < lo)) continue;
    (*mu)[j] = lo;
    if (holds(*mu)) return true;
    (*mu)[j] = 0;
  }
  // Only columns positive at some vertex where c is negative can lift it: the others are
  // left at 0 (a solution with them is still one without), and so are repeated columns.
  std::vector<size_t> useful;
  for (size_t j = 0; j < h; ++j) {
    bool lifts = false;
    for (size_t v = 0; v < vertices && !lifts; ++v) lifts = c[v] < 0 && g[j][v] > 0;
    if (!lifts) continue;
    bool repeated = false;
    for (size_t k : useful) repeated = repeated || g[k] == g[j];
    if (!repeated) useful.push_back(j);
  }
  if (useful.empty()) return false;
  using Q = CGAL::Gmpq;
  // Σ_j g[j][v] μ_j ≥ −c[v], μ ≥ 0, no objective.
  CGAL::Quadratic_program<Q> lp(CGAL::LARGER, true, Q(0), false, Q(0));
  for (size_t v = 0; v < vertices; ++v) {
    for (size_t k = 0; k < useful.size(); ++k) {
      const mpq_class& a = g[useful[k]][v];
      if (a != 0) lp.set_a(static_cast<int>(k), static_cast<int>(v), Q(a.get_mpq_t()));
    }
    const mpq_class rhs = -c[v];
    lp.set_b(static_cast<int>(v), Q(rhs.get_mpq_t()));
  }
  const CGAL::Quadratic_program_solution<Q> s = CGAL::solve_linear_program(lp, Q());
  if (s.is_infeasible()) return false;
  if (!s.is_optimal()) return false;  // unbounded cannot happen without an objective
  size_t k = 0;
  for (auto it = s.variable_values_begin(); it != s.variable_values_end() && k < useful.size();
       ++it, ++k) {
    const mpq_class num(it->numerator().mpq()), den(it->denominator().mpq());
    (*mu)[useful[k]] = num / den;
  }
  const bool non_negative =
      std::all_of(mu->begin(), mu->end(), [](const mpq_class& x) { return x >= 0; });
  if (!non_negative || !holds(*mu))
    throw std::logic_error("exact LP: the multipliers found do not satisfy the system");
  return true;
}

}  // namespace ccert::reachability::internal
