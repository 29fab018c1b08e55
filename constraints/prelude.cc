#include "constraints/prelude.h"

namespace ccert::constraints {
namespace {

using Side = BuiltinInequality::Side;

// Control constraints, velocity level: u = q̇(k+1), q(k+1) = q + u δt.
void AddControlBuiltins(std::vector<Builtin>* out) {
  std::vector<Builtin>& b = *out;
  b.push_back({"F_P",
               ConstraintKind::kControl,
               ForEach::kJoint,
               "18–19",
               "naive joint position limit: reach the limit in at most one step",
               {},
               {},
               {{Side::kUpper, "u[j] <= (q_max[j] - q[j]) / dt"},
                {Side::kLower, "u[j] >= (q_min[j] - q[j]) / dt"}},
               {}});
  b.push_back({"F_V",
               ConstraintKind::kControl,
               ForEach::kJoint,
               "20–21",
               "joint velocity limit",
               {},
               {},
               {{Side::kUpper, "u[j] <= qd_max[j]"}, {Side::kLower, "u[j] >= qd_min[j]"}},
               {}});
  b.push_back({"F_A",
               ConstraintKind::kControl,
               ForEach::kJoint,
               "23–24",
               "joint acceleration limit by finite difference: (u - qd) / dt within limits",
               {},
               {},
               {{Side::kUpper, "u[j] <= qd[j] + qdd_max[j] * dt"},
                {Side::kLower, "u[j] >= qd[j] + qdd_min[j] * dt"}},
               {}});
  // Eq 27 as printed has a sign slip; this is the consistent mirror of eq 26 (DESIGN.md §2).
  // Eq 26 is (d + (s² − s)|q̈|δt²/2) / ((s + 1) δt) with s = r / e, r = sqrt(2|q̈| max(d, 0)),
  // e = |q̈| δt. Since s²|q̈|δt²/2 = max(d, 0), it equals r − 1.5e + 1.5e²/(r + e) + min(d, 0)/δt
  // = r (1 − 1.5e/(r + e)) + min(d, 0)/δt. Neither form carries the cancellation of s² against
  // d (it made the proof of case study 2 need 3× the boxes), and each encloses best in its own
  // region, so the bound is written with both (equal_forms: the enclosures are intersected):
  // * The sum reads r once per term. Its derivative 1 − 1.5e²/(r + e)² reads r once, so the
  //   mean-value forms the induction relies on away from the limit are tight.
  // * Near the limit (r → 0, where the bound is −r/2 + O(r²)) the sum cancels r against
  //   1.5e²/(r + e): its enclosure is 2.5× the width of r's there, the product's 0.5×. There
  //   the square root has no mean-value form; at δt = 0.05 s this is where the boxes were.
  // tests/constraints/prelude_test.cc checks both forms against eq 26 as printed.
  b.push_back(
      {"F_P'",
       ConstraintKind::kControl,
       ForEach::kJoint,
       "26–29",
       "braking-aware joint position limit (eq 27 corrected); range shrinks by "
       "|qdd| dt^2 / 8 (eq 30)",
       {},
       {},
       {{Side::kUpper,
         "let d = q_max[j] - q[j]; let e = abs(qdd_min[j]) * dt;"
         " let r = sqrt(2 * abs(qdd_min[j]) * max(d, 0));"
         " u[j] <= equal_forms(r - 1.5 * e + 1.5 * e^2 / (r + e), r * (1 - 1.5 * e / (r + e)))"
         " + min(d, 0) / dt"},
        {Side::kLower,
         "let d = q[j] - q_min[j]; let e = abs(qdd_max[j]) * dt;"
         " let r = sqrt(2 * abs(qdd_max[j]) * max(d, 0));"
         " u[j] >= -(equal_forms(r - 1.5 * e + 1.5 * e^2 / (r + e), r * (1 - 1.5 * e / (r + e)))"
         " + min(d, 0) / dt)"}},
       {}});
  // min over integers n = m + 1 >= 1 of (d + |qdd| dt^2 n (n - 1) / 2) / (n dt); the
  // function is convex in n with its real minimum at s1, so the integer minimum is at
  // floor(s1) or ceil(s1), both in {n0, n0 + 1} with n0 = max(1, floor(s1)).
  b.push_back(
      {"F_P*",
       ConstraintKind::kControl,
       ForEach::kJoint,
       "26–29 (exact)",
       "exact discrete braking bound: least conservative compatible position limit",
       {},
       {},
       {{Side::kUpper,
         "let d = q_max[j] - q[j]; let acc = abs(qdd_min[j]);"
         " let n0 = max(1, floor(sqrt(2 * acc * max(d, 0)) / (acc * dt)));"
         " u[j] <= min_over(n, n0, n0 + 1, (d + acc * dt^2 * n * (n - 1) / 2) / (n * dt))"},
        {Side::kLower,
         "let d = q[j] - q_min[j]; let acc = abs(qdd_max[j]);"
         " let n0 = max(1, floor(sqrt(2 * acc * max(d, 0)) / (acc * dt)));"
         " u[j] >= -min_over(n, n0, n0 + 1, (d + acc * dt^2 * n * (n - 1) / 2) / (n * dt))"}},
       {}});
  b.push_back({"F_O",
               ConstraintKind::kControl,
               ForEach::kPair,
               "22",
               "collision avoidance: approach speed J_AB u at most d_AB / dt",
               {},
               {},
               {{Side::kUpper, "jab_u() <= distance() / dt"}},
               {}});
  // Eq 36 as printed has a sign slip: the approach speed J_AB u is bounded by the damper.
  b.push_back({"F_C",
               ConstraintKind::kControl,
               ForEach::kPair,
               "35–36",
               "Faverjon-Tournassoud velocity damper inside the influence distance d_i",
               {"a", "d_s", "d_i"},
               "distance() <= d_i",
               {{Side::kUpper, "jab_u() <= a * (distance() - d_s) / (d_i - d_s)"}},
               {}});
  b.push_back({"F_J",
               ConstraintKind::kControl,
               ForEach::kJoint,
               "",
               "joint jerk limit: ((u - qd) / dt - qdd) / dt within limits (beyond the paper)",
               {},
               {},
               {{Side::kUpper, "((u[j] - qd[j]) / dt - qdd[j]) / dt <= qddd_max[j]"},
                {Side::kLower, "((u[j] - qd[j]) / dt - qdd[j]) / dt >= qddd_min[j]"}},
               {}});
}

// E-state constraints (eq 10–17).
void AddEStateBuiltins(std::vector<Builtin>* out) {
  std::vector<Builtin>& b = *out;
  b.push_back({"f_P",
               ConstraintKind::kEState,
               ForEach::kJoint,
               "10–11",
               "joint position within its limits",
               {},
               {},
               {{Side::kUpper, "q[j] <= q_max[j]"}, {Side::kLower, "q[j] >= q_min[j]"}},
               {}});
  b.push_back({"f_V",
               ConstraintKind::kEState,
               ForEach::kJoint,
               "12–13",
               "joint velocity within its limits",
               {},
               {},
               {{Side::kUpper, "qd[j] <= qd_max[j]"}, {Side::kLower, "qd[j] >= qd_min[j]"}},
               {}});
  b.push_back({"f_A",
               ConstraintKind::kEState,
               ForEach::kJoint,
               "14–15",
               "joint acceleration within its limits",
               {},
               {},
               {{Side::kUpper, "qdd[j] <= qdd_max[j]"}, {Side::kLower, "qdd[j] >= qdd_min[j]"}},
               {}});
  b.push_back({"f_J",
               ConstraintKind::kEState,
               ForEach::kJoint,
               "",
               "joint jerk within its limits",
               {},
               {},
               {},
               "the jerk is not part of the e-state at one instant (it depends on the next "
               "control); use the control constraint F_J"});
  b.push_back({"f_O",
               ConstraintKind::kEState,
               ForEach::kPair,
               "16–17",
               "no collision: distance between link and obstacle non-negative",
               {},
               {},
               {{Side::kLower, "distance() >= 0"}},
               {}});
}

std::vector<Builtin> MakeBuiltins() {
  std::vector<Builtin> b;
  AddControlBuiltins(&b);
  AddEStateBuiltins(&b);
  return b;
}

}  // namespace

const std::vector<Builtin>& Builtins() {
  static const std::vector<Builtin> kBuiltins = MakeBuiltins();
  return kBuiltins;
}

const Builtin* FindBuiltin(std::string_view name) {
  for (const Builtin& b : Builtins())
    if (b.name == name) return &b;
  return nullptr;
}

}  // namespace ccert::constraints
