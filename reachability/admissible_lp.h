// Emptiness of the admissible control set C_A(σ) = {u : a_i·u ≤ b_i} at one e-state
// (DESIGN.md §3 item 1): a fast double-precision Chebyshev-margin LP for search loops and an
// exact rational confirmation (CGAL, behind reachability/internal/exact_lp.cc) that names a
// minimal conflicting subset. Standard library and constraints/ types only: no CGAL or GMP
// type may appear here.
#pragma once

#include <array>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "constraints/constraint_set.h"

namespace ccert::reachability {

/// Largest number of joints the fast LP handles (the maximiser is stored inline).
inline constexpr int kMaxLpJoints = 16;

/// A read-only view of evaluated control rows a u ≤ b at one σ: `a` is dense row-major
/// (num_rows × num_joints), `b` has num_rows entries ([unit of the row], +∞ = no bound),
/// `active` is empty (every row active) or has num_rows entries; rows with kFalse are
/// skipped, rows with kTrue or kUnknown are used (for a point σ there is no kUnknown).
struct AdmissibleRowsView {
  int num_joints = 0;
  std::span<const double> a;
  std::span<const double> b;
  std::span<const constraints::Truth> active;
  int num_rows() const { return static_cast<int>(b.size()); }
};

/// The view of constraints::ControlRows<double> (no copy; `rows` must outlive the view).
AdmissibleRowsView ViewOf(const constraints::ControlRows<double>& rows);

/// Box and cap that keep the margin LP bounded.
struct LpBounds {
  /// |u_j| ≤ u_bound[j] [unit of u, e.g. rad/s], e.g. the velocity limits; empty = no
  /// bound; entries may be +∞ and must be ≥ 0. The box is part of the set whose emptiness
  /// is decided (C_A ∩ box), but its faces do not shrink the margin.
  std::vector<double> u_bound;
  /// r ≤ margin_cap [unit of u]; the fast result is kCapped when the cap is reached.
  double margin_cap = 1e3;
};

enum class FastLpStatus {
  kOptimal,           // margin is the (double-precision) maximum
  kCapped,            // the margin reached LpBounds::margin_cap: non-empty, margin ≥ cap
  kInfeasible,        // a row with a = 0 and b < 0 (or b = −∞): empty whatever u
  kNumericalTrouble,  // NaN input, singular basis or iteration limit: no verdict
  kBadInput,          // sizes do not match the workspace or the view
};

/// What the fast LP returns. u holds num_joints entries of the maximiser u* [unit of u].
struct FastLpResult {
  FastLpStatus status = FastLpStatus::kNumericalTrouble;
  /// Chebyshev margin r* [unit of u]: the radius of the largest ball centred in the box and
  /// inside every row (rows normalised to ‖a_i‖₂ = 1); r* < 0 ⇔ C_A ∩ box is empty.
  /// −∞ when kInfeasible, NaN when kNumericalTrouble or kBadInput.
  double margin = std::numeric_limits<double>::quiet_NaN();
  std::array<double, kMaxLpJoints> u{};
  int iterations = 0;  // simplex pivots
  bool empty() const {
    return status == FastLpStatus::kInfeasible ||
           (status == FastLpStatus::kOptimal && margin < 0.0);
  }
};

/// Preallocated storage of the fast LP (Pinocchio's Data): sized once for num_joints and up
/// to max_rows rows, reused across calls; one workspace per thread.
class LpWorkspace {
 public:
  /// Throws std::invalid_argument unless 1 ≤ num_joints ≤ kMaxLpJoints and max_rows ≥ 0.
  LpWorkspace(int num_joints, int max_rows);

  int num_joints() const { return num_joints_; }
  int max_rows() const { return max_rows_; }

 private:
  friend FastLpResult ChebyshevMargin(const AdmissibleRowsView&, const LpBounds&,
                                      LpWorkspace*) noexcept;
  int num_joints_;
  int max_rows_;
  std::vector<double> g_;         // normalised constraint rows (a_i/‖a_i‖, 1), dimension d
  std::vector<double> h_;         // their right-hand sides b_i/‖a_i‖
  std::vector<int> source_row_;   // input row of each normalised row
  std::vector<double> binv_;      // inverse of the working-set matrix, d × d, row-major
  std::vector<double> basis_;     // working-set matrix itself (for refactorisation)
  std::vector<double> x_;         // current point (u, r)
  std::vector<double> p_;         // edge direction
  std::vector<double> alpha_;     // g_k^T B^{-1} of the entering row
  std::vector<int> slot_;         // constraint id in each working-set slot (< 0: pseudo)
  std::vector<char> in_working_;  // per constraint id
  std::vector<double> slack_;     // h_k − g_k·x per constraint id
  std::vector<double> gp_;        // g_k·p per constraint id
  std::vector<int> candidates_;   // blocking constraint ids of one ratio test
  std::vector<double> lo_, hi_;   // per-joint interval of the one-joint rows and the box
  std::vector<double> gcol_;      // the â of g_, column-major (n × max_rows)
};

/// Chebyshev margin r* = max r s.t. â_i·u + r ≤ b̂_i (â_i = a_i/‖a_i‖₂, b̂_i = b_i/‖a_i‖₂), u in
/// the box of `bounds`, r ≤ bounds.margin_cap. Rows with b = +∞ or active == kFalse are
/// skipped; a row with a = 0 is skipped when b ≥ 0 and makes the result kInfeasible when
/// b < 0. Bounded-variable primal simplex in inequality form on (u, r), dimension n + 1,
/// Dantzig pricing with Bland's rule while pivots are degenerate (no cycling). Does not
/// allocate, never throws. Soundness: double precision, not a proof — the verdict can be
/// wrong when |r*| is within ~1e-9 of 0 (relative to the size of b̂); confirm with
/// ExactEmptiness. Preconditions (else kBadInput): rows.num_joints == workspace's,
/// rows.num_rows() ≤ its max_rows, bounds.u_bound empty or of num_joints entries.
FastLpResult ChebyshevMargin(const AdmissibleRowsView& rows, const LpBounds& bounds,
                             LpWorkspace* workspace) noexcept;

/// Exact shape of C_A ∩ box.
enum class ExactShape {
  kEmpty,
  kNoInterior,       // non-empty, lower-dimensional (a point, a segment, …): margin 0
  kFullDimensional,  // contains a ball of positive radius: margin > 0
};

/// One member of a conflict: an input row, or a face of the box of LpBounds.
struct ConflictMember {
  enum class Kind { kRow, kUpperBound, kLowerBound };  // a_i u ≤ b_i, u_j ≤ U_j, −u_j ≤ U_j
  Kind kind = Kind::kRow;
  int index = 0;           // input row i, or joint j for a bound
  std::string multiplier;  // Farkas multiplier λ > 0 as an exact rational "p/q" (or "p")
};

struct ExactLpResult {
  ExactShape shape = ExactShape::kEmpty;
  bool empty = false;
  /// Dimension of the affine hull of C_A ∩ box: −1 when empty, 0 for a single point,
  /// num_joints when full-dimensional.
  int dimension = -1;
  /// When empty: a minimal (irreducible) infeasible subset — dropping any one member leaves a
  /// feasible system — with multipliers λ (Σλ = 1) such that Σλ·a = 0 and Σλ·b < 0 exactly.
  std::vector<ConflictMember> conflict;
  /// The input rows of `conflict`, ascending (indices into the input).
  std::vector<int> conflicting_rows;
  int exact_solves = 0;  // CGAL LP solves spent (feasibility, margin sign, reduction)
  /// True when a face of the LpBounds box is in `conflict`: the emptiness needs the box.
  bool ConflictUsesBox() const {
    for (const ConflictMember& m : conflict)
      if (m.kind != ConflictMember::Kind::kRow) return true;
    return false;
  }
};

/// Exact emptiness of C_A ∩ box with the rows converted exactly from the doubles (every
/// double is a rational) and solved by CGAL's LP solver in exact arithmetic. The shape
/// decides the sign of the margin exactly (kNoInterior is margin 0), and `dimension` the
/// affine dimension of the set. Rows are skipped as in ChebyshevMargin; margin_cap is
/// ignored. Cost (exact solves): 2 when full-dimensional; when there is no interior, 2 plus
/// one implicit-equality test per row tight at the margin maximiser (up to one per row on a
/// degenerate cone); when empty, 1 plus at most one per member of the Farkas support
/// (deletion filter). Measured for 6 joints and 30 rows: ~1.2 ms non-empty, ~1.0 ms empty
/// (median CPU time, RelWithDebInfo, loaded machine). Soundness: exact; every Farkas certificate
/// and every feasible point is re-checked in GMP rationals. Allocates. Throws std::invalid_argument
/// when sizes do not match, an entry of b is NaN or one of a is not finite.
ExactLpResult ExactEmptiness(const AdmissibleRowsView& rows, const LpBounds& bounds);

}  // namespace ccert::reachability
