// The fast Chebyshev-margin LP (a small dense primal simplex in inequality form) and the
// public entry of the exact check. Standard library only; the exact check lives in
// reachability/internal/exact_lp.cc, the one translation unit that sees CGAL.
#include "reachability/admissible_lp.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "reachability/internal/exact_lp.h"

namespace ccert::reachability {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Tolerances of the simplex. Rows are normalised (‖â_i‖₂ = 1, the r coefficient is 1), so the
// entries of every constraint row are O(1) and these are absolute:
// - a reduced cost (dual value) λ_w counts as negative below −kDualTolerance [1];
// - a ratio-test denominator g_k·p counts only above kPivotTolerance·‖p‖∞ [1];
// - the Harris ratio test lets a blocking row be crossed by at most kPrimalTolerance
//   [unit of u] to pick a larger (better conditioned) pivot; Bland mode uses the plain test;
// - a step of length ≤ kDegenerateStep counts as degenerate and turns on Bland's rule
//   (smallest constraint id leaves and enters) until a step makes progress, so the simplex
//   cannot cycle; Dantzig's rule (most negative λ) is used otherwise.
constexpr double kDualTolerance = 1e-11;
constexpr double kPivotTolerance = 1e-10;
constexpr double kPrimalTolerance = 1e-10;
constexpr double kDegenerateStep = 1e-14;
// Refactorise B⁻¹ from scratch after this many product-form updates.
constexpr int kRefactorEvery = 48;

FastLpResult Failure(FastLpStatus status) {
  FastLpResult result;
  result.status = status;
  result.margin = kNaN;
  return result;
}

// ‖a‖₂ without overflow or underflow for any finite a; NaN if an entry is NaN, +∞ if one is ±∞.
// The plain sum of squares is used when it is safely inside the normal range.
double Norm(const double* a, int n) {
  double sum = 0.0;
  for (int j = 0; j < n; ++j) sum += a[j] * a[j];
  if (sum > 1e-280 && sum < 1e280) return std::sqrt(sum);
  double scale = 0.0;
  for (int j = 0; j < n; ++j) {
    if (std::isnan(a[j])) return kNaN;
    scale = std::max(scale, std::abs(a[j]));
  }
  if (scale == 0.0 || std::isinf(scale)) return scale;
  sum = 0.0;
  for (int j = 0; j < n; ++j) {
    const double s = a[j] / scale;
    sum += s * s;
  }
  return scale * std::sqrt(sum);
}

// Gauss–Jordan inverse with partial pivoting of the d × d row-major matrix m (destroyed) into
// inv. False when a pivot is (numerically) zero.
bool Invert(double* m, double* inv, int d) {
  for (int i = 0; i < d * d; ++i) inv[i] = 0.0;
  for (int i = 0; i < d; ++i) inv[i * d + i] = 1.0;
  for (int c = 0; c < d; ++c) {
    int pivot = c;
    for (int r = c + 1; r < d; ++r)
      if (std::abs(m[r * d + c]) > std::abs(m[pivot * d + c])) pivot = r;
    if (!(std::abs(m[pivot * d + c]) > 1e-13)) return false;
    if (pivot != c) {
      for (int j = 0; j < d; ++j) {
        std::swap(m[c * d + j], m[pivot * d + j]);
        std::swap(inv[c * d + j], inv[pivot * d + j]);
      }
    }
    const double scale = 1.0 / m[c * d + c];
    for (int j = 0; j < d; ++j) {
      m[c * d + j] *= scale;
      inv[c * d + j] *= scale;
    }
    for (int r = 0; r < d; ++r) {
      if (r == c) continue;
      const double f = m[r * d + c];
      if (f == 0.0) continue;
      for (int j = 0; j < d; ++j) {
        m[r * d + j] -= f * m[c * d + j];
        inv[r * d + j] -= f * inv[c * d + j];
      }
    }
  }
  return true;
}

}  // namespace

AdmissibleRowsView ViewOf(const constraints::ControlRows<double>& rows) {
  return AdmissibleRowsView{rows.num_joints, rows.a, rows.b, rows.active};
}

LpWorkspace::LpWorkspace(int num_joints, int max_rows)
    : num_joints_(num_joints), max_rows_(max_rows) {
  if (num_joints < 1 || num_joints > kMaxLpJoints || max_rows < 0) {
    throw std::invalid_argument(
        "LpWorkspace: need 1 <= num_joints <= " + std::to_string(kMaxLpJoints) +
        " and max_rows >= 0, got " + std::to_string(num_joints) + ", " + std::to_string(max_rows));
  }
  const size_t d = static_cast<size_t>(num_joints) + 1;
  const size_t m = static_cast<size_t>(max_rows);
  const size_t ids = m + 2 * static_cast<size_t>(num_joints) + 1;
  g_.assign(m * d, 0.0);
  h_.assign(m, 0.0);
  source_row_.assign(m, 0);
  binv_.assign(d * d, 0.0);
  basis_.assign(d * d, 0.0);
  x_.assign(d, 0.0);
  p_.assign(d, 0.0);
  alpha_.assign(d, 0.0);
  slot_.assign(d, 0);
  in_working_.assign(ids, 0);
  slack_.assign(ids, 0.0);
  candidates_.assign(ids, 0);
  lo_.assign(static_cast<size_t>(num_joints), 0.0);
  hi_.assign(static_cast<size_t>(num_joints), 0.0);
  gcol_.assign(m * static_cast<size_t>(num_joints), 0.0);
  gp_.assign(ids, 0.0);
}

// Inequality-form simplex on x = (u, r) ∈ R^d, d = n + 1: maximise c·x = r subject to
// g_k·x ≤ h_k over the constraint ids k: normalised rows [0, mm), upper box faces u_j ≤ U_j
// [mm, mm + n), lower faces −u_j ≤ U_j [mm + n, mm + 2n) and the cap r ≤ cap (mm + 2n).
// The working set holds d linearly independent equations, one per slot: a constraint id, or
// a pseudo-constraint u_j = x_j (slot id −1 − j) that fixes a coordinate not yet bounded by
// a constraint. B is the matrix of their rows; λ = B⁻ᵀc are the dual values (the last row of
// B⁻¹ since c = e_r). A constraint slot with λ < 0, or a pseudo slot with λ ≠ 0, leaves along
// the edge p = sign(λ)·B⁻¹e_w (c·p = |λ| > 0); the ratio test picks the blocking constraint.
// The start is feasible by construction: u = 0 (inside the symmetric box), r = the smallest
// right-hand side, so no phase one is needed.
FastLpResult ChebyshevMargin(const AdmissibleRowsView& rows, const LpBounds& bounds,
                             LpWorkspace* workspace) noexcept {
  if (workspace == nullptr) return Failure(FastLpStatus::kBadInput);
  LpWorkspace& w = *workspace;
  const int n = w.num_joints_;
  const int d = n + 1;
  const int m = rows.num_rows();
  if (rows.num_joints != n || m > w.max_rows_ ||
      rows.a.size() != static_cast<size_t>(m) * static_cast<size_t>(n) ||
      (!rows.active.empty() && rows.active.size() != static_cast<size_t>(m)) ||
      (!bounds.u_bound.empty() && bounds.u_bound.size() != static_cast<size_t>(n))) {
    return Failure(FastLpStatus::kBadInput);
  }
  const double cap = bounds.margin_cap;
  if (!(cap > 0.0) || std::isinf(cap)) return Failure(FastLpStatus::kBadInput);
  for (double u_bound : bounds.u_bound)
    if (!(u_bound >= 0.0)) return Failure(FastLpStatus::kBadInput);

  FastLpResult result;
  auto u_bound = [&](int j) {
    return bounds.u_bound.empty() ? kInf : bounds.u_bound[static_cast<size_t>(j)];
  };
  // Per-joint interval [lo_j, hi_j] of the box and the rows on one joint only (F_P, F_V, F_A
  // are of that kind): its centre is the starting point.
  double* lo = w.lo_.data();
  double* hi = w.hi_.data();
  for (int j = 0; j < n; ++j) {
    hi[j] = u_bound(j);
    lo[j] = -hi[j];
  }
  // Normalise the rows that take part.
  int mm = 0;
  for (int i = 0; i < m; ++i) {
    if (!rows.active.empty() && rows.active[static_cast<size_t>(i)] == constraints::Truth::kFalse)
      continue;
    const double b = rows.b[static_cast<size_t>(i)];
    if (std::isnan(b)) return Failure(FastLpStatus::kNumericalTrouble);
    if (b == kInf) continue;
    const double* a = rows.a.data() + static_cast<size_t>(i) * static_cast<size_t>(n);
    const double norm = Norm(a, n);
    if (std::isnan(norm) || std::isinf(norm)) return Failure(FastLpStatus::kNumericalTrouble);
    if (norm == 0.0 || b == -kInf) {
      if (b >= 0.0) continue;  // 0 ≤ b: holds for every u
      result.status = FastLpStatus::kInfeasible;
      result.margin = -kInf;
      return result;
    }
    const double h = b / norm;
    if (std::isinf(h)) {
      if (h > 0.0) continue;
      return Failure(FastLpStatus::kNumericalTrouble);
    }
    double* g = w.g_.data() + static_cast<size_t>(mm) * static_cast<size_t>(d);
    const double inverse = 1.0 / norm;
    int nonzeros = 0;
    int joint = 0;
    for (int j = 0; j < n; ++j) {
      g[j] = a[j] * inverse;
      if (a[j] != 0.0) {
        ++nonzeros;
        joint = j;
      }
      w.gcol_[static_cast<size_t>(j) * static_cast<size_t>(w.max_rows_) + static_cast<size_t>(mm)] =
          g[j];
    }
    if (nonzeros == 1) {  // â_j = ±1 exactly: u_j ≤ h or u_j ≥ −h
      if (a[joint] > 0.0) {
        hi[joint] = std::min(hi[joint], h);
      } else {
        lo[joint] = std::max(lo[joint], -h);
      }
    }
    g[n] = 1.0;
    w.h_[static_cast<size_t>(mm)] = h;
    w.source_row_[static_cast<size_t>(mm)] = i;
    ++mm;
  }
  const int num_ids = mm + 2 * n + 1;
  const int cap_id = mm + 2 * n;
  auto rhs = [&](int k) {
    if (k < mm) return w.h_[static_cast<size_t>(k)];
    if (k < cap_id) return u_bound((k - mm) % n);
    return cap;
  };
  auto dot = [&](int k, const double* v) {
    if (k < mm) {
      const double* g = w.g_.data() + static_cast<size_t>(k) * static_cast<size_t>(d);
      double s = 0.0;
      for (int j = 0; j < d; ++j) s += g[j] * v[j];
      return s;
    }
    if (k < mm + n) return v[k - mm];
    if (k < cap_id) return -v[k - mm - n];
    return v[n];
  };
  // Strided dot with column `col` of B⁻¹.
  double* binv = w.binv_.data();
  auto dot_column = [&](int k, int col) {
    if (k < mm) {
      const double* g = w.g_.data() + static_cast<size_t>(k) * static_cast<size_t>(d);
      double s = 0.0;
      for (int j = 0; j < d; ++j) s += g[j] * binv[j * d + col];
      return s;
    }
    if (k < mm + n) return binv[(k - mm) * d + col];
    if (k < cap_id) return -binv[(k - mm - n) * d + col];
    return binv[n * d + col];
  };
  auto refactor = [&]() {
    double* bm = w.basis_.data();
    for (int s = 0; s < d; ++s) {
      double* row = bm + s * d;
      for (int j = 0; j < d; ++j) row[j] = 0.0;
      const int k = w.slot_[static_cast<size_t>(s)];
      if (k < 0) {
        row[-1 - k] = 1.0;
      } else if (k < mm) {
        const double* g = w.g_.data() + static_cast<size_t>(k) * static_cast<size_t>(d);
        for (int j = 0; j < d; ++j) row[j] = g[j];
      } else if (k < mm + n) {
        row[k - mm] = 1.0;
      } else if (k < cap_id) {
        row[k - mm - n] = -1.0;
      } else {
        row[n] = 1.0;
      }
    }
    return Invert(bm, binv, d);
  };

  // Start: u_j = the centre of [lo_j, hi_j] (inside the box), r = min(cap, min_k slack_k);
  // working set = pseudo u_j fixed and the tightest row. A joint that no tight row involves
  // keeps its pseudo-constraint (λ = 0), so separable sets need few pivots.
  double* x = w.x_.data();
  for (int j = 0; j < n; ++j) {
    const double bound = u_bound(j);
    double centre = 0.0;
    if (std::isfinite(lo[j]) && std::isfinite(hi[j])) {
      centre = 0.5 * lo[j] + 0.5 * hi[j];
    } else if (std::isfinite(lo[j])) {
      centre = std::max(lo[j], 0.0);
    } else if (std::isfinite(hi[j])) {
      centre = std::min(hi[j], 0.0);
    }
    x[j] = std::clamp(centre, -bound, bound);
  }
  int first = cap_id;
  double r0 = cap;
  for (int k = 0; k < mm; ++k) {
    const double* g = w.g_.data() + static_cast<size_t>(k) * static_cast<size_t>(d);
    double s = 0.0;
    for (int j = 0; j < n; ++j) s += g[j] * x[j];
    if (w.h_[static_cast<size_t>(k)] - s < r0) {
      r0 = w.h_[static_cast<size_t>(k)] - s;
      first = k;
    }
  }
  x[n] = r0;
  for (int k = 0; k < num_ids; ++k) w.in_working_[static_cast<size_t>(k)] = 0;
  for (int j = 0; j < n; ++j) w.slot_[static_cast<size_t>(j)] = -1 - j;
  w.slot_[static_cast<size_t>(n)] = first;
  w.in_working_[static_cast<size_t>(first)] = 1;
  // B = [I 0; ĝ 1] has B⁻¹ = [I 0; −ĝ 1] (ĝ = 0 for the cap).
  for (int i = 0; i < d * d; ++i) binv[i] = 0.0;
  for (int i = 0; i < d; ++i) binv[i * d + i] = 1.0;
  if (first < mm) {
    const double* g = w.g_.data() + static_cast<size_t>(first) * static_cast<size_t>(d);
    for (int j = 0; j < n; ++j) binv[n * d + j] = -g[j];
  }

  // Slacks h_k − g_k·x of every constraint (+∞ for an infinite box face), kept up to date.
  double* slack = w.slack_.data();
  double* gps = w.gp_.data();
  int* candidates = w.candidates_.data();
  const double* gcol = w.gcol_.data();
  const size_t max_rows = static_cast<size_t>(w.max_rows_);
  for (int k = 0; k < num_ids; ++k) slack[k] = rhs(k) - dot(k, x);

  const int max_iterations = 20 * num_ids + 100;
  bool bland = false;
  int since_refactor = 0;
  bool converged = false;
  double* p = w.p_.data();
  double* alpha = w.alpha_.data();
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    // Pricing: pseudo slots first (a free coordinate leaves the working set for good), then
    // the constraint slot with the most negative λ (Bland: the smallest constraint id).
    int leave = -1;
    double best = 0.0;
    for (int s = 0; s < d; ++s) {
      const double lambda = binv[n * d + s];
      if (w.slot_[static_cast<size_t>(s)] < 0 && std::abs(lambda) > kDualTolerance &&
          std::abs(lambda) > best) {
        best = std::abs(lambda);
        leave = s;
      }
    }
    if (leave < 0) {
      for (int s = 0; s < d; ++s) {
        const int k = w.slot_[static_cast<size_t>(s)];
        const double lambda = binv[n * d + s];
        if (k < 0 || lambda >= -kDualTolerance) continue;
        if (leave < 0 || (bland ? k < w.slot_[static_cast<size_t>(leave)] : lambda < best)) {
          leave = s;
          best = lambda;
        }
      }
    }
    if (leave < 0) {
      converged = true;
      break;
    }
    const double sign = binv[n * d + leave] > 0.0 ? 1.0 : -1.0;
    double p_norm = 0.0;
    for (int j = 0; j < d; ++j) {
      p[j] = sign * binv[j * d + leave];
      p_norm = std::max(p_norm, std::abs(p[j]));
    }
    // Ratio test (Harris two-pass; plain with smallest-id ties in Bland mode). g_k·p is
    // computed once per constraint (for the rows as a column-major product) and kept for the
    // slack update; the step to each blocking constraint is kept for the second pass.
    const double pivot_floor = kPivotTolerance * std::max(1.0, p_norm);
    const double relax = bland ? 0.0 : kPrimalTolerance;
    {
      double* __restrict out = gps;
      for (int k = 0; k < mm; ++k) out[k] = p[n];
      for (int j = 0; j < n; ++j) {
        const double pj = p[j];
        if (pj == 0.0) continue;  // early edges move few coordinates
        const double* __restrict column = gcol + static_cast<size_t>(j) * max_rows;
        for (int k = 0; k < mm; ++k) out[k] += column[k] * pj;
      }
    }
    for (int k = mm; k < num_ids; ++k) gps[k] = dot(k, p);
    // t_bound = min over blocking k of (room_k + relax)/gp_k, kept as the fraction
    // bound_num/bound_den (gp > 0) so that the ratio test needs a single division.
    int num_candidates = 0;
    double bound_num = kInf;
    double bound_den = 1.0;
    for (int k = 0; k < num_ids; ++k) {
      const double gp = gps[k];
      if (!(gp > pivot_floor) || w.in_working_[static_cast<size_t>(k)] || slack[k] == kInf)
        continue;
      candidates[num_candidates++] = k;
      const double room = std::max(0.0, slack[k]) + relax;
      if (room * bound_den < bound_num * gp) {
        bound_num = room;
        bound_den = gp;
      }
    }
    if (num_candidates == 0) return Failure(FastLpStatus::kNumericalTrouble);  // cannot happen
    int enter = -1;
    double enter_gp = 0.0;
    const double widen = bland ? 1.0 + 1e-12 : 1.0;
    for (int c = 0; c < num_candidates; ++c) {
      const int k = candidates[c];
      const double gp = gps[k];
      if (std::max(0.0, slack[k]) * bound_den > bound_num * gp * widen) continue;
      if (enter < 0 || (!bland && gp > enter_gp)) {  // Bland: ids ascend, keep the first
        enter = k;
        enter_gp = gp;
      }
    }
    if (enter < 0) return Failure(FastLpStatus::kNumericalTrouble);
    const double step = std::max(0.0, slack[enter]) / enter_gp;
    bland = step <= kDegenerateStep;
    for (int j = 0; j < d; ++j) x[j] += step * p[j];
    for (int k = 0; k < num_ids; ++k)
      if (slack[k] != kInf) slack[k] -= step * gps[k];
    slack[enter] = 0.0;
    // Product-form update of B⁻¹ for row `leave` of B replaced by g_enter.
    for (int v = 0; v < d; ++v) alpha[v] = dot_column(enter, v);
    const double pivot = alpha[leave];
    if (!(std::abs(pivot) > 0.0)) return Failure(FastLpStatus::kNumericalTrouble);
    for (int i = 0; i < d; ++i) binv[i * d + leave] /= pivot;
    for (int v = 0; v < d; ++v) {
      if (v == leave || alpha[v] == 0.0) continue;
      for (int i = 0; i < d; ++i) binv[i * d + v] -= alpha[v] * binv[i * d + leave];
    }
    const int old = w.slot_[static_cast<size_t>(leave)];
    if (old >= 0) w.in_working_[static_cast<size_t>(old)] = 0;
    w.slot_[static_cast<size_t>(leave)] = enter;
    w.in_working_[static_cast<size_t>(enter)] = 1;
    ++result.iterations;
    if (++since_refactor >= kRefactorEvery) {
      since_refactor = 0;
      if (!refactor()) return Failure(FastLpStatus::kNumericalTrouble);
      for (int k = 0; k < num_ids; ++k)
        if (slack[k] != kInf) slack[k] = rhs(k) - dot(k, x);
    }
  }
  if (!converged) return Failure(FastLpStatus::kNumericalTrouble);

  // The reported margin is recomputed at the final u (clamped into the box): the smallest
  // normalised slack, so margin and u* are consistent to the rounding of one dot product.
  for (int j = 0; j < n; ++j) {
    const double bound = u_bound(j);
    result.u[static_cast<size_t>(j)] = std::clamp(x[j], -bound, bound);
  }
  double margin = cap;
  for (int k = 0; k < mm; ++k) {
    const double* g = w.g_.data() + static_cast<size_t>(k) * static_cast<size_t>(d);
    double s = 0.0;
    for (int j = 0; j < n; ++j) s += g[j] * result.u[static_cast<size_t>(j)];
    margin = std::min(margin, w.h_[static_cast<size_t>(k)] - s);
  }
  // The simplex iterate and the recomputed margin disagree only through accumulated rounding.
  const double drift = std::abs(margin - x[n]);
  if (!(drift <= 1e-7 * (1.0 + std::abs(margin)))) {
    return Failure(FastLpStatus::kNumericalTrouble);
  }
  result.margin = margin;
  result.status = margin >= cap ? FastLpStatus::kCapped : FastLpStatus::kOptimal;
  return result;
}

ExactLpResult ExactEmptiness(const AdmissibleRowsView& rows, const LpBounds& bounds) {
  const int n = rows.num_joints;
  const int m = rows.num_rows();
  if (n < 1 || rows.a.size() != static_cast<size_t>(m) * static_cast<size_t>(n) ||
      (!rows.active.empty() && rows.active.size() != static_cast<size_t>(m)) ||
      (!bounds.u_bound.empty() && bounds.u_bound.size() != static_cast<size_t>(n))) {
    throw std::invalid_argument("ExactEmptiness: sizes do not match (" + std::to_string(m) +
                                " rows, " + std::to_string(n) + " joints)");
  }
  for (double v : rows.a)
    if (!std::isfinite(v)) throw std::invalid_argument("ExactEmptiness: a has a non-finite entry");
  for (double v : rows.b)
    if (std::isnan(v)) throw std::invalid_argument("ExactEmptiness: b has a NaN entry");
  for (double v : bounds.u_bound)
    if (!(v >= 0.0)) throw std::invalid_argument("ExactEmptiness: u_bound must be >= 0");

  // The system handed to the exact solver: the rows that take part, then the finite box faces.
  internal::ExactSystem system;
  system.num_joints = n;
  for (int i = 0; i < m; ++i) {
    if (!rows.active.empty() && rows.active[static_cast<size_t>(i)] == constraints::Truth::kFalse)
      continue;
    const double b = rows.b[static_cast<size_t>(i)];
    if (b == kInf) continue;
    const double* a = rows.a.data() + static_cast<size_t>(i) * static_cast<size_t>(n);
    system.a.insert(system.a.end(), a, a + n);
    system.b.push_back(b);
    system.members.push_back({ConflictMember::Kind::kRow, i, {}});
  }
  for (int j = 0; j < n && !bounds.u_bound.empty(); ++j) {
    const double bound = bounds.u_bound[static_cast<size_t>(j)];
    if (bound == kInf) continue;
    for (double sign : {1.0, -1.0}) {
      for (int c = 0; c < n; ++c) system.a.push_back(c == j ? sign : 0.0);
      system.b.push_back(bound);
      system.members.push_back(
          {sign > 0 ? ConflictMember::Kind::kUpperBound : ConflictMember::Kind::kLowerBound,
           j,
           {}});
    }
  }
  ExactLpResult result = internal::SolveExact(system);
  for (const ConflictMember& member : result.conflict)
    if (member.kind == ConflictMember::Kind::kRow) result.conflicting_rows.push_back(member.index);
  std::sort(result.conflicting_rows.begin(), result.conflicting_rows.end());
  return result;
}

}  // namespace ccert::reachability
