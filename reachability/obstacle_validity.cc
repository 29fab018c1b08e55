#include "reachability/obstacle_validity.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <queue>
#include <random>
#include <stdexcept>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "constraints/robot_evaluator.h"
#include "model/kinematics.h"

// Derivation of the bound (DESIGN.md §3.4). Notation: link element A (convex), obstacle B
// (convex), closest points a0 ∈ A, b0 ∈ B at the start of the period, d = |b0 − a0|, unit
// n = (b0 − a0)/d, J_AB = nᵀ J_lin(a0) (model/geometry.h), Δq(t) = q(t) − q(0), and
// h_X(m) = max_{x∈X} m·x the support function.
//
// (1) Separating plane. B ⊂ {x : n·x ≥ n·b0} (B convex, b0 its closest point to a0), and
// |p − b| ≥ n·(b − p), so for every t the signed distance satisfies
//     D(t) ≥ n·b0 − h_{A(t)}(n) = d − [h_{A(t)}(n) − h_{A(0)}(n)],
// using h_{A(0)}(n) = n·a0 (A convex, a0 its closest point). For penetration the same number
// bounds −depth (translating A by that much along −n separates the half-spaces).
// (2) Rigid motion about the element centre c: A(t) = c(t) + R(t)(A(0) − c(0)), so
//     h_{A(t)}(n) − h_{A(0)}(n) = n·Δc + [h_S(R(t)ᵀn) − h_S(n)],  S = A(0) − c(0),
// and J_AB·Δq = n·J_c Δq + n·(w × (a0 − c)), w = J_ω(q0) Δq = Σ_i z_i Δq_i. Hence
//     D(t) ≥ d − J_AB·Δq(t) − E(t),
//     E(t) = n·(Δc − J_c Δq)  +  [h_S(Rᵀn) − h_S(n) − n·(w × (a0 − c))].
// (3) Translation term: Taylor's theorem along the straight segment q0 → q(t) (only the
// end point matters, so it holds for every execution path): |Δc − J_c Δq| ≤ ½ Σ_ij |Δq_i|
// |Δq_j| H_ij with H_ij ≥ |∂²c/∂q_i∂q_j|. For i before j (or i = j) in the chain,
// ∂c/∂q_j = z_j × (c − o_j) (revolute) or z_j (prismatic), and ∂/∂q_i of it is z_i × (·)
// for a revolute i (rigid rotation) and 0 for a prismatic i; so H_ij ≤ |c − o_j| ≤ L_j(c)
// (revolute j; L_j the sum of the joint offsets from j down to the link plus the travel of
// prismatic joints in between plus |c| in the link frame), 1 (prismatic j, revolute i) or 0.
// With |Δq_i| ≤ V_i t (V_i = the velocity box; for linear_ramp Δq_i / t is a convex
// combination of q̇_i and u_i), the term is ≤ ½ A_c t², A_c = Σ_ij V_i V_j H_ij.
// (4) Rotation term. θ(t), the angle between the element's axis e at 0 and at t, is at most
// ∫|ω × e| ≤ Ω⊥ t (de/dt = ω × e), and |w × e0| ≤ Ω⊥ t, with Ω⊥ = the sup over the joint
// box (widened by V δt) and the velocity box of |Σ_i v_i z_i × e| (found by branch and
// bound below). Per shape (ℓ half length, ρ radius):
//   sphere:   h_S is constant and (a0 − c) ∥ n, so the term is 0.
//   capsule:  h_S(m) = ℓ|m·e| + ρ|m| changes by ≤ ℓ θ (|m·e| is 1-Lipschitz in the angle of
//             e); a0 − c = sℓe + ρn, |s| ≤ 1, so |n·(w × (a0 − c))| = ℓ|s| |n·(w × e)| ≤ ℓ Ω⊥ t.
//             Term ≤ 2ℓ Ω⊥ t: a segment lying flat on a face, its closest point at one end,
//             tipping — the far end approaches at 2ℓ|ω⊥| while J_AB sees −ℓ|ω⊥|. Tight.
//   cylinder: h_S(m) = ℓ|cos φ| + ρ sin φ, φ = angle(m, e), is √(ℓ²+ρ²)-Lipschitz in φ, and
//             φ moves by ≤ θ; (a0 − c) × n = (sℓβ − ρ'α)(e × r̂) (n = αe + βr̂, ρ' ≤ ρ) is
//             ⊥ e with norm ≤ √(ℓ²+ρ²). Term ≤ 2√(ℓ²+ρ²) Ω⊥ t.
//   box (any convex S inside a ball of radius r about c): h_S is r-Lipschitz in m, R moves
//             m = Rᵀn by an angle ≤ Ω t (Ω = the same sup of |Σ v_i z_i|, no axis), and
//             |a0 − c| ≤ r. Term ≤ 2r Ω t.
// So E(t) ≤ k Ω t + ½ A_c t² (k, Ω per shape as above): first order in t for elongated
// elements (the tipping effect), second order only for spheres.
// (5) From E to the envelope. exact / zoh_velocity: J_AB Δq(t) = J_AB u t ≤ b t, so the
// row's promise d − b t ≥ 0 (F_O: b = d/δt) makes D(t) ≥ −E(δt): e_c = E(δt). F_C (b =
// a(d − d_s)/(d_i − d_s), active for d ≤ d_i): for d ≥ d_s, d − b t ≥ d_s − max(0, aδt −
// (d_i − d_s)), for d < d_s, d − b t ≥ d; so D ≥ min(d, d_s) − E(δt) − max(0, aδt −
// (d_i − d_s)). linear_ramp: J_AB Δq(t) = J_AB u t + J_AB (q̇ − u)(t − t²/(2δt)) and
// |J_AB (q̇ − u)| ≤ Σ_j (L_j(c) + r)|q̇_j − u_j| =: V_Δ, |q̇_j − u_j| ≤ max(|q̈_m|, q̈_M) δt when
// both F_A rows of joint j are in the set (else the velocity box width): add V_Δ δt / 2.
// (6) Several elements on one link: the row is that of the closest element e*; another
// element e starts at d_e ≥ d and its points move at most at V_e = Σ_j V_j (L_j(c_e) + r_e),
// so D_e(t) ≥ d − V_e t: e_c ≥ V_e δt covers it (coarse, first order, always sound).
// Assumptions the bound rests on: convex elements and obstacles (meshes are refused), the
// exact geometry (kFcl distances are not guaranteed, model/geometry.h), q(0) in the joint
// limits, q̇, u in the velocity box.

namespace ccert::reachability {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The joints from the root down to `link`, root first.
std::vector<int> PathJoints(const model::RobotModel& robot, int link) {
  std::vector<int> joints;
  for (int l = link; l >= 0;) {
    const int j = robot.links()[static_cast<size_t>(l)].parent_joint;
    if (j < 0) break;
    joints.push_back(j);
    l = robot.joints()[static_cast<size_t>(j)].parent_link;
  }
  std::reverse(joints.begin(), joints.end());
  return joints;
}

bool IsMovable(model::JointType t) { return t != model::JointType::kFixed; }
bool IsRevolute(model::JointType t) {
  return t == model::JointType::kRevolute || t == model::JointType::kContinuous;
}

// Per-joint data the bound needs, in the q order of the case.
struct JointBox {
  std::vector<double> v;       // velocity box V_j [rad/s]
  std::vector<double> lo, hi;  // position box widened by V_j δt (±π for unlimited)
  std::vector<double> band;    // bound on |u_j − q̇_j| (linear_ramp)
};

JointBox MakeJointBox(const constraints::Case& c, double dt) {
  const constraints::EStateSchema& s = c.schema;
  const size_t n = static_cast<size_t>(s.num_joints());
  JointBox box;
  box.v.resize(n);
  box.lo.resize(n);
  box.hi.resize(n);
  box.band.resize(n);
  // Which joints have both F_A rows (then |u − q̇| ≤ max(|q̈_m|, q̈_M) δt).
  std::vector<int> fa(n, 0);
  for (const constraints::RowInfo& r : c.constraints.rows())
    if (r.builtin == "F_A" && r.joint >= 0)
      fa[static_cast<size_t>(r.joint)] |= (r.side == constraints::RowSide::kUpper ? 1 : 2);
  for (size_t j = 0; j < n; ++j) {
    const constraints::JointParameters& p = s.joint_limits[j];
    box.v[j] = std::max(std::abs(p.qd_min), std::abs(p.qd_max));
    const bool limited = std::isfinite(p.q_min) && std::isfinite(p.q_max);
    box.lo[j] = limited ? p.q_min - box.v[j] * dt : -std::numbers::pi;
    box.hi[j] = limited ? p.q_max + box.v[j] * dt : std::numbers::pi;
    if (box.hi[j] - box.lo[j] > 2 * std::numbers::pi) {
      box.lo[j] = -std::numbers::pi;
      box.hi[j] = std::numbers::pi;
    }
    const double acc = std::max(std::abs(p.qdd_min), std::abs(p.qdd_max));
    box.band[j] =
        (fa[j] == 3 && std::isfinite(acc)) ? std::min(acc * dt, 2 * box.v[j]) : 2 * box.v[j];
  }
  return box;
}

// One moving joint on a link's path.
struct ChainJoint {
  int joint = -1;  // index into robot.joints()
  int dof = -1;    // index into q
  bool revolute = true;
};

// L_j(p): bound on |p − o_j| for a point p fixed in `link`'s frame at `p_link` (plus
// `extra`), o_j the origin of joint `path[k]`: the joint offsets after it, the travel of
// prismatic joints after it, and |p_link| + extra.
double LeverBound(const model::RobotModel& robot, const std::vector<int>& path, size_t k,
                  const Eigen::Vector3d& p_link, double extra, const JointBox& box) {
  double sum = p_link.norm() + extra;
  for (size_t i = k + 1; i < path.size(); ++i) {
    const model::Joint& joint = robot.joints()[static_cast<size_t>(path[i])];
    sum += joint.origin.translation().norm();
    if (joint.type == model::JointType::kPrismatic) {
      const int dof = robot.dof_of_joint()[static_cast<size_t>(path[i])];
      sum += dof >= 0 ? std::max(std::abs(box.lo[static_cast<size_t>(dof)]),
                                 std::abs(box.hi[static_cast<size_t>(dof)]))
                      : std::abs(robot.locked_positions()[static_cast<size_t>(path[i])]);
    }
  }
  return sum;
}

// Sound upper bound of Ω = sup over the widened joint box and the velocity box of
// |Σ_i v_i a_i(q)|, a_i = z_i × e (axis given) or z_i (no axis), over the revolute moving
// joints of the link. Branch and bound on G² = |w|²: for a box with centre q_c and half
// widths h, G²(q) ≤ G²(q_c) + Σ_k |∂_k G²(q_c)| h_k + ½ M (Σ_k h_k)², M ≥ |∂_k∂_l G²|
// everywhere (Taylor with Lagrange remainder). M: every unit vector x rotated by the joints
// has |∂_k x| ≤ 1 and |∂_k∂_l x| ≤ 2; so |∂_k a_i| ≤ 2 and |∂_k∂_l a_i| ≤ 6 for a cross
// product (1 and 2 without axis), |w| ≤ S = Σ V_i, and |∂_k∂_l G²| = 2|∂_k w·∂_l w +
// w·∂_k∂_l w| ≤ 2 S² (c1² + c2). The maximum over v is at a vertex of the velocity box (G² is
// convex in v); v and −v give the same value, so the first sign is fixed. The first revolute
// joint is not a variable: rotating about z_1 turns every a_i rigidly and keeps |w|.
class AngularSpeedBound {
 public:
  AngularSpeedBound(const model::RobotModel& robot, const std::vector<ChainJoint>& chain, int link,
                    bool has_axis, const Eigen::Vector3d& axis_link, const JointBox& box,
                    double tolerance, int budget)
      : robot_(robot),
        ws_(robot),
        link_(link),
        has_axis_(has_axis),
        axis_link_(axis_link),
        box_(box),
        tolerance_(tolerance),
        budget_(budget) {
    for (const ChainJoint& c : chain)
      if (c.revolute) revolute_.push_back(c);
  }

  double Compute() {
    const size_t m = revolute_.size();
    if (m == 0) return 0.0;
    double s = 0.0;
    for (const ChainJoint& c : revolute_) s += box_.v[static_cast<size_t>(c.dof)];
    // 2^(m−1) sign vertices per box: beyond 12 joints keep the triangle bound Σ V_i.
    if (m > 12) return s;
    const double c1 = has_axis_ ? 2.0 : 1.0, c2 = has_axis_ ? 6.0 : 2.0;
    curvature_ = 2.0 * s * s * (c1 * c1 + c2);
    q_ = Eigen::VectorXd::Zero(robot_.num_dofs());
    for (int d = 0; d < robot_.num_dofs(); ++d)
      q_[d] = std::clamp(0.0, box_.lo[static_cast<size_t>(d)], box_.hi[static_cast<size_t>(d)]);
    // Variables: revolute joints after the first.
    std::vector<double> lo, hi;
    for (size_t i = 1; i < m; ++i) {
      lo.push_back(box_.lo[static_cast<size_t>(revolute_[i].dof)]);
      hi.push_back(box_.hi[static_cast<size_t>(revolute_[i].dof)]);
    }
    struct Node {
      double upper;
      std::vector<double> lo, hi;
      bool operator<(const Node& o) const { return upper < o.upper; }
    };
    std::priority_queue<Node> queue;
    double best = 0.0;
    auto push = [&](std::vector<double> l, std::vector<double> h) {
      double value = 0.0, upper = 0.0;
      Bound(l, h, &value, &upper);
      best = std::max(best, value);
      queue.push({upper, std::move(l), std::move(h)});
    };
    push(lo, hi);
    int evaluations = 1;
    double result = s;
    while (!queue.empty()) {
      const Node top = queue.top();
      const double scale = (1.0 + tolerance_) * (1.0 + tolerance_);
      if (top.upper <= best * scale || evaluations >= budget_ || top.lo.empty()) {
        result = std::sqrt(std::max(top.upper, best));
        break;
      }
      queue.pop();
      size_t k = 0;
      for (size_t i = 1; i < top.lo.size(); ++i)
        if (top.hi[i] - top.lo[i] > top.hi[k] - top.lo[k]) k = i;
      const double mid = 0.5 * (top.lo[k] + top.hi[k]);
      std::vector<double> h1 = top.hi, l2 = top.lo;
      h1[k] = mid;
      l2[k] = mid;
      push(top.lo, h1);
      push(l2, top.hi);
      evaluations += 2;
    }
    return std::min(result * (1.0 + 1e-12), s);
  }

 private:
  // G² at the centre (max over sign vertices) and its Taylor upper bound over the box.
  void Bound(const std::vector<double>& lo, const std::vector<double>& hi, double* value,
             double* upper) {
    const size_t m = revolute_.size();
    const size_t nv = lo.size();  // == m − 1
    std::vector<double> h(nv);
    double hsum = 0.0;
    for (size_t k = 0; k < nv; ++k) {
      q_[revolute_[k + 1].dof] = 0.5 * (lo[k] + hi[k]);
      h[k] = 0.5 * (hi[k] - lo[k]);
      hsum += h[k];
    }
    model::ComputeLinkPoses(robot_, q_, &ws_);
    const Eigen::Vector3d e = model::LinkPose(ws_, link_).linear() * axis_link_;
    z_.resize(m);
    for (size_t i = 0; i < m; ++i) z_[i] = ws_.joint_axis_world(revolute_[i].joint);
    // a_i and ∂_k a_i (k over the variables, joint revolute_[k + 1]).
    a_.resize(m);
    da_.assign(m * nv, Eigen::Vector3d::Zero());
    for (size_t i = 0; i < m; ++i) {
      a_[i] = has_axis_ ? Eigen::Vector3d(z_[i].cross(e)) : z_[i];
      for (size_t k = 0; k < nv; ++k) {
        const Eigen::Vector3d& zk = z_[k + 1];
        const Eigen::Vector3d dz =
            (k + 1 < i) ? Eigen::Vector3d(zk.cross(z_[i])) : Eigen::Vector3d::Zero();
        if (has_axis_) {
          da_[i * nv + k] = dz.cross(e) + z_[i].cross(zk.cross(e));
        } else {
          da_[i * nv + k] = dz;
        }
      }
    }
    double best_value = 0.0, best_upper = 0.0;
    const size_t vertices = size_t{1} << (m - 1);
    for (size_t mask = 0; mask < vertices; ++mask) {
      Eigen::Vector3d w = Eigen::Vector3d::Zero();
      for (size_t i = 0; i < m; ++i) {
        const double sign = (i > 0 && ((mask >> (i - 1)) & 1U)) ? -1.0 : 1.0;
        w += sign * box_.v[static_cast<size_t>(revolute_[i].dof)] * a_[i];
      }
      double u = w.squaredNorm();
      best_value = std::max(best_value, u);
      for (size_t k = 0; k < nv; ++k) {
        Eigen::Vector3d dw = Eigen::Vector3d::Zero();
        for (size_t i = 0; i < m; ++i) {
          const double sign = (i > 0 && ((mask >> (i - 1)) & 1U)) ? -1.0 : 1.0;
          dw += sign * box_.v[static_cast<size_t>(revolute_[i].dof)] * da_[i * nv + k];
        }
        u += std::abs(2.0 * w.dot(dw)) * h[k];
      }
      best_upper = std::max(best_upper, u);
    }
    *value = best_value;
    *upper = best_upper + 0.5 * curvature_ * hsum * hsum;
  }

  const model::RobotModel& robot_;
  model::KinematicsWorkspace ws_;
  int link_;
  bool has_axis_;
  Eigen::Vector3d axis_link_;
  const JointBox& box_;
  double tolerance_;
  int budget_;
  double curvature_ = 0.0;
  std::vector<ChainJoint> revolute_;
  Eigen::VectorXd q_;
  std::vector<Eigen::Vector3d> z_, a_, da_;
};

// The bound of one collision element of a link, as functions of δt.
struct ElementBound {
  double k_rot = 0.0;         // E's first-order coefficient is k_rot · Ω [m/rad]
  bool uses_axis = false;     // Ω⊥ about the element's axis (capsule, cylinder) or Ω
  Eigen::Vector3d axis_link;  // the element's axis in the link frame
  double accel = 0.0;         // A_c [m/s²]
  std::vector<double> lever;  // L_j(c) + r per dof (0 for joints that do not move it)
  double speed = 0.0;         // V_e = Σ_j V_j (L_j(c) + r) [m/s]
};

struct LinkBound {
  std::vector<ElementBound> elements;
  std::string unsupported;  // non-empty: why the link cannot be analysed
};

LinkBound MakeLinkBound(const constraints::Case& c, int link, const JointBox& box) {
  const model::RobotModel& robot = c.robot;
  LinkBound out;
  const std::vector<int> path = PathJoints(robot, link);
  const size_t n = static_cast<size_t>(robot.num_dofs());
  for (const model::CollisionElement& el : robot.links()[static_cast<size_t>(link)].collisions) {
    ElementBound b;
    const model::Shape& s = el.shape;
    double r = 0.0;
    b.axis_link = el.origin.linear() * Eigen::Vector3d::UnitZ();
    switch (s.kind) {
      case model::ShapeKind::kSphere:
        r = s.radius;
        break;
      case model::ShapeKind::kCapsule:
        r = 0.5 * s.length + s.radius;
        b.k_rot = s.length;  // 2ℓ
        b.uses_axis = true;
        break;
      case model::ShapeKind::kCylinder:
        r = std::hypot(0.5 * s.length, s.radius);
        b.k_rot = 2.0 * r;
        b.uses_axis = true;
        break;
      case model::ShapeKind::kBox:
        r = 0.5 * s.size.norm();
        b.k_rot = 2.0 * r;
        break;
      default:
        out.unsupported = std::string("link element '") + el.name + "' is a " +
                          model::ShapeKindName(s.kind) +
                          " (the bound needs convex elements: sphere, capsule, cylinder, box)";
        return out;
    }
    const Eigen::Vector3d centre = el.origin.translation();
    b.lever.assign(n, 0.0);
    std::vector<double> dist(path.size(), 0.0);  // L_j(c) per path joint
    for (size_t k = 0; k < path.size(); ++k) {
      const model::Joint& joint = robot.joints()[static_cast<size_t>(path[k])];
      const int dof = robot.dof_of_joint()[static_cast<size_t>(path[k])];
      if (dof < 0 || !IsMovable(joint.type)) continue;
      dist[k] = LeverBound(robot, path, k, centre, 0.0, box);
      const double lever = IsRevolute(joint.type) ? dist[k] + r : 1.0;
      b.lever[static_cast<size_t>(dof)] = lever;
      b.speed += box.v[static_cast<size_t>(dof)] * lever;
    }
    // A_c = Σ_ij V_i V_j H_ij, H_ij for the earlier i and the later j (section (3)).
    for (size_t i = 0; i < path.size(); ++i) {
      const model::Joint& ji = robot.joints()[static_cast<size_t>(path[i])];
      const int di = robot.dof_of_joint()[static_cast<size_t>(path[i])];
      if (di < 0 || !IsRevolute(ji.type)) continue;  // a prismatic earlier joint gives 0
      for (size_t j = i; j < path.size(); ++j) {
        const model::Joint& jj = robot.joints()[static_cast<size_t>(path[j])];
        const int dj = robot.dof_of_joint()[static_cast<size_t>(path[j])];
        if (dj < 0 || !IsMovable(jj.type)) continue;
        const double hij = IsRevolute(jj.type) ? dist[j] : 1.0;
        const double term = box.v[static_cast<size_t>(di)] * box.v[static_cast<size_t>(dj)] * hij;
        b.accel += (i == j) ? term : 2.0 * term;
      }
    }
    out.elements.push_back(b);
  }
  return out;
}

// Bound on the error of one pair at period dt, given the angular speeds of its elements.
struct PairBoundTerms {
  double error = 0.0;  // E(δt) (+ the several-element term)
  double ramp = 0.0;   // V_Δ δt / 2 (linear_ramp only)
};

PairBoundTerms PairBound(const LinkBound& link, const std::vector<double>& omega,
                         const JointBox& box_at_dt, double dt, bool ramp) {
  PairBoundTerms t;
  double speed_max = 0.0, speed_second = 0.0;
  for (size_t e = 0; e < link.elements.size(); ++e) {
    const ElementBound& b = link.elements[e];
    t.error = std::max(t.error, b.k_rot * omega[e] * dt + 0.5 * b.accel * dt * dt);
    if (ramp) {
      double v_delta = 0.0;
      for (size_t j = 0; j < b.lever.size(); ++j) v_delta += b.lever[j] * box_at_dt.band[j];
      t.ramp = std::max(t.ramp, 0.5 * v_delta * dt);
    }
    if (b.speed > speed_max) {
      speed_second = speed_max;
      speed_max = b.speed;
    } else {
      speed_second = std::max(speed_second, b.speed);
    }
  }
  // Section (6): another element than the closest one may approach unseen by the row; its
  // error relative to the row's prediction is at most (V_e* + V_e) δt.
  if (link.elements.size() > 1) t.error = std::max(t.error, (speed_max + speed_second) * dt);
  return t;
}

double DamperOvershoot(double a, double d_s, double d_i, double dt) {
  return std::max(0.0, a * dt - (d_i - d_s));
}

double SpecParam(const constraints::ConstraintSpec& spec, const std::string& key) {
  for (const auto& [name, value] : spec.params)
    if (name == key) return value;
  return std::numeric_limits<double>::quiet_NaN();
}

// The dense simulation of one (q, q̇, u): error of every pair's linearisation at every
// substep, max per pair.
struct Trial {
  std::vector<double> q, qd, u;
};

class Simulator {
 public:
  Simulator(constraints::RobotEvaluator* evaluator, double dt, bool ramp, int substeps)
      : ev_(evaluator), dt_(dt), ramp_(ramp), substeps_(std::max(1, substeps)) {
    const size_t n = static_cast<size_t>(ev_->num_joints());
    state_.q.assign(n, 0.0);
    state_.qd.assign(n, 0.0);
    state_.qdd.assign(n, 0.0);
  }

  // errors[p] = max_t (d − J_AB Δq(t) − D(t)), times[p] its t; false when the start is
  // unusable (NaN distance).
  // `substeps` (0: the simulator's) sets the time resolution of this run. Substeps where the
  // pair penetrates (D(t) < 0) are skipped: FCL's penetration depths are approximate (EPA),
  // and this is a lower bound on the error, evidence only.
  bool Run(const Trial& trial, std::vector<double>* errors, std::vector<double>* times,
           int substeps = 0) {
    const int steps = substeps > 0 ? substeps : substeps_;
    const size_t n = trial.q.size();
    const int pairs = ev_->num_pairs();
    state_.q = trial.q;
    state_.qd = trial.qd;
    if (!ev_->Evaluate(state_)) return false;
    d0_.resize(static_cast<size_t>(pairs));
    jab0_.resize(static_cast<size_t>(pairs) * n);
    for (int p = 0; p < pairs; ++p) {
      d0_[static_cast<size_t>(p)] = ev_->distance(p);
      const auto jab = ev_->jab(p);
      std::copy(jab.begin(), jab.end(), jab0_.begin() + static_cast<std::ptrdiff_t>(p * n));
    }
    errors->assign(static_cast<size_t>(pairs), -kInf);
    times->assign(static_cast<size_t>(pairs), 0.0);
    std::vector<double> dq(n);
    for (int s = 1; s <= steps; ++s) {
      const double t = dt_ * s / steps;
      for (size_t j = 0; j < n; ++j) {
        dq[j] = ramp_ ? trial.qd[j] * t + (trial.u[j] - trial.qd[j]) * t * t / (2 * dt_)
                      : trial.u[j] * t;
        state_.q[j] = trial.q[j] + dq[j];
      }
      if (!ev_->Evaluate(state_)) continue;
      for (int p = 0; p < pairs; ++p) {
        // Only instant-safe starts (d ≥ 0): the bound is about separated closest points,
        // and FCL penetration depths are approximate.
        if (!(d0_[static_cast<size_t>(p)] >= 0.0)) continue;
        double predicted = d0_[static_cast<size_t>(p)];
        for (size_t j = 0; j < n; ++j) predicted -= jab0_[static_cast<size_t>(p) * n + j] * dq[j];
        if (!(ev_->distance(p) >= 0.0)) continue;
        const double err = predicted - ev_->distance(p);
        if (err > (*errors)[static_cast<size_t>(p)]) {
          (*errors)[static_cast<size_t>(p)] = err;
          (*times)[static_cast<size_t>(p)] = t;
        }
      }
    }
    return true;
  }

 private:
  constraints::RobotEvaluator* ev_;
  double dt_;
  bool ramp_;
  int substeps_;
  constraints::RobotState state_;
  std::vector<double> d0_, jab0_;
};

}  // namespace

ObstacleValidity AnalyseObstacleValidity(const constraints::Case& loaded,
                                         const ObstacleValidityOptions& options) {
  ObstacleValidity out;
  const constraints::EStateSchema& schema = loaded.schema;
  const model::RobotModel& robot = loaded.robot;
  const double dt = loaded.control.dt;
  const bool ramp = loaded.control.execution == constraints::ExecutionModel::kLinearRamp;
  const double e_c = loaded.envelopes.cartesian;
  out.method =
      "separating-plane bound: E(dt) = k*Omega*dt + A*dt^2/2 per element (tipping of the "
      "element's extent at the bounded angular speed Omega, by branch and bound over the "
      "joint box; second-order Taylor term of its centre), checked by dense simulation (" +
      std::to_string(options.substeps) + " substeps), line scans and adversarial search";
  auto incomplete = [&](const std::string& why) {
    out.complete = false;
    if (!out.reason_if_not.empty()) out.reason_if_not += "; ";
    out.reason_if_not += why;
  };

  // The rows this analysis covers.
  struct RowTask {
    int row = -1, pair = -1, link = -1;
    bool damper = false;
    double a = 0, d_s = 0, d_i = 0;
  };
  std::vector<RowTask> tasks;
  for (int r = 0; r < loaded.constraints.num_rows(); ++r) {
    const constraints::RowInfo& info = loaded.constraints.rows()[static_cast<size_t>(r)];
    if (!info.reads_geometry) continue;
    if ((info.builtin != "F_O" && info.builtin != "F_C") || info.pair < 0) {
      incomplete("row " + info.label + " reads the geometry but is not a built-in F_O or F_C");
      continue;
    }
    RowTask t;
    t.row = r;
    t.pair = info.pair;
    const constraints::GeometricPair& gp = schema.pairs[static_cast<size_t>(info.pair)];
    t.link = robot.FindLink(schema.link_names[static_cast<size_t>(gp.link)]);
    if (info.builtin == "F_C") {
      t.damper = true;
      const constraints::ConstraintSpec& spec =
          loaded.control_constraints[static_cast<size_t>(info.spec_index)];
      t.a = SpecParam(spec, "a");
      t.d_s = SpecParam(spec, "d_s");
      t.d_i = SpecParam(spec, "d_i");
      if (!(std::isfinite(t.a) && std::isfinite(t.d_s) && std::isfinite(t.d_i))) {
        incomplete("row " + info.label + ": damper parameters a, d_s, d_i not found");
        continue;
      }
    }
    const model::CollisionElement& obstacle = loaded.obstacles[static_cast<size_t>(gp.obstacle)];
    if (obstacle.shape.kind == model::ShapeKind::kMesh) {
      incomplete("row " + info.label + ": obstacle '" + obstacle.name +
                 "' is a mesh (the bound needs a convex obstacle)");
      continue;
    }
    tasks.push_back(t);
  }
  out.largest_dt_s = kInf;
  if (tasks.empty()) return out;

  for (size_t j = 0; j < static_cast<size_t>(schema.num_joints()); ++j)
    if (!std::isfinite(std::max(std::abs(schema.joint_limits[j].qd_min),
                                std::abs(schema.joint_limits[j].qd_max)))) {
      throw std::invalid_argument("obstacle validity: joint " + schema.joint_names[j] +
                                  " has no velocity limit");
    }

  // Sound bounds per link, at the case's δt; Ω per element by branch and bound.
  const JointBox box = MakeJointBox(loaded, dt);
  struct LinkData {
    LinkBound bound;
    std::vector<double> omega;  // per element, widening at the case's δt
    bool ready = false;
  };
  std::vector<LinkData> links(robot.links().size());
  auto omega_for = [&](int link, const JointBox& b) {
    const LinkBound& lb = links[static_cast<size_t>(link)].bound;
    std::vector<ChainJoint> chain;
    for (int j : PathJoints(robot, link)) {
      const int dof = robot.dof_of_joint()[static_cast<size_t>(j)];
      const model::JointType type = robot.joints()[static_cast<size_t>(j)].type;
      if (dof >= 0 && IsMovable(type)) chain.push_back({j, dof, IsRevolute(type)});
    }
    std::vector<double> omega;
    for (const ElementBound& e : lb.elements) {
      if (e.k_rot == 0.0) {
        omega.push_back(0.0);
        continue;
      }
      AngularSpeedBound bnb(robot, chain, link, e.uses_axis, e.axis_link, b,
                            options.angular_speed_tolerance, options.angular_speed_box_budget);
      omega.push_back(bnb.Compute());
    }
    return omega;
  };
  for (const RowTask& t : tasks) {
    LinkData& ld = links[static_cast<size_t>(t.link)];
    if (ld.ready) continue;
    ld.bound = MakeLinkBound(loaded, t.link, box);
    if (ld.bound.unsupported.empty()) ld.omega = omega_for(t.link, box);
    ld.ready = true;
  }

  // Required envelope at a period `period` with the angular speeds `omega` (valid for every
  // period up to the widening they were computed with).
  auto required = [&](const RowTask& t, const std::vector<double>& omega, double period) {
    const JointBox b = MakeJointBox(loaded, period);
    const PairBoundTerms terms =
        PairBound(links[static_cast<size_t>(t.link)].bound, omega, b, period, ramp);
    double req = terms.error + terms.ramp;
    if (t.damper) req += DamperOvershoot(t.a, t.d_s, t.d_i, period);
    return req;
  };
  // Largest period ≤ hi with required ≤ e_c (required increases with the period).
  auto solve = [&](const RowTask& t, const std::vector<double>& omega, double hi) {
    if (required(t, omega, hi) <= e_c) return hi;
    double lo = 0.0;
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (lo + hi);
      (required(t, omega, mid) <= e_c ? lo : hi) = mid;
    }
    return lo;
  };

  // Larger periods than the case's need Ω over a wider joint box: per link, bound Ω with
  // the widening at `hi` (twice the largest candidate of its pairs) so that every answer
  // (≤ hi) is sound.
  std::vector<double> hi_of_link(robot.links().size(), 0.0);
  for (const RowTask& t : tasks) {
    const LinkData& ld = links[static_cast<size_t>(t.link)];
    if (!ld.bound.unsupported.empty() || required(t, ld.omega, dt) > e_c) continue;
    const double hi = std::max(dt, std::min(1.0, 2.0 * solve(t, ld.omega, 1.0)));
    hi_of_link[static_cast<size_t>(t.link)] = std::max(hi_of_link[static_cast<size_t>(t.link)], hi);
  }
  std::vector<std::vector<double>> wide_omega(robot.links().size());
  for (size_t l = 0; l < hi_of_link.size(); ++l)
    if (hi_of_link[l] > 0.0)
      wide_omega[l] = omega_for(static_cast<int>(l), MakeJointBox(loaded, hi_of_link[l]));

  for (const RowTask& t : tasks) {
    const constraints::RowInfo& info = loaded.constraints.rows()[static_cast<size_t>(t.row)];
    const constraints::GeometricPair& gp = schema.pairs[static_cast<size_t>(t.pair)];
    PairValidity pv;
    pv.link = schema.link_names[static_cast<size_t>(gp.link)];
    pv.obstacle = schema.obstacle_names[static_cast<size_t>(gp.obstacle)];
    pv.row_label = info.label;
    pv.builtin = info.builtin;
    const LinkData& ld = links[static_cast<size_t>(t.link)];
    if (!ld.bound.unsupported.empty()) {
      incomplete("row " + info.label + ": " + ld.bound.unsupported);
      pv.error_bound_m = pv.required_envelope_m = kInf;
      out.pairs.push_back(std::move(pv));
      continue;
    }
    const PairBoundTerms terms = PairBound(ld.bound, ld.omega, box, dt, ramp);
    pv.error_bound_m = terms.error + terms.ramp;
    pv.required_envelope_m = required(t, ld.omega, dt);
    if (pv.required_envelope_m > e_c) {
      pv.largest_dt_s = solve(t, ld.omega, dt);
    } else {
      const double hi = hi_of_link[static_cast<size_t>(t.link)];
      pv.largest_dt_s = solve(t, wide_omega[static_cast<size_t>(t.link)], hi);
      if (pv.largest_dt_s >= 1.0) pv.largest_dt_s = kInf;
    }
    out.pairs.push_back(std::move(pv));
  }

  // Dense simulation of random admissible motions, then a local adversarial search per pair.
  model::LoadResult<constraints::RobotEvaluator> evaluator =
      constraints::RobotEvaluator::Create(loaded);
  if (!evaluator.ok())
    throw std::invalid_argument("obstacle validity: the case's scene cannot be built");
  Simulator sim(&*evaluator.value, dt, ramp, options.substeps);
  const JointBox strict = MakeJointBox(loaded, 0.0);
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const size_t n = static_cast<size_t>(schema.num_joints());
  auto random_trial = [&]() {
    Trial tr;
    tr.q.resize(n);
    tr.u.resize(n);
    tr.qd.resize(n);
    for (size_t j = 0; j < n; ++j) {
      tr.q[j] = strict.lo[j] + (strict.hi[j] - strict.lo[j]) * unit(rng);
      tr.u[j] = (unit(rng) < 0.5 ? -1.0 : 1.0) * box.v[j];
      const double delta = box.band[j] * (2.0 * unit(rng) - 1.0);
      tr.qd[j] = std::clamp(tr.u[j] + delta, -box.v[j], box.v[j]);
    }
    return tr;
  };
  std::vector<Trial> best_trial(out.pairs.size());
  std::vector<double> errors, times;
  // Runs one trial at `substeps` (0: options.substeps); keeps each pair's worst.
  auto record = [&](const Trial& tr, int substeps) {
    if (!sim.Run(tr, &errors, &times, substeps)) return false;
    for (size_t i = 0; i < out.pairs.size(); ++i) {
      const int p = tasks[i].pair;
      const double err = errors[static_cast<size_t>(p)];
      if (err > out.pairs[i].observed_worst_m || out.pairs[i].q.empty()) {
        out.pairs[i].observed_worst_m = std::max(err, out.pairs[i].observed_worst_m);
        out.pairs[i].q = tr.q;
        out.pairs[i].qd = tr.qd;
        out.pairs[i].u = tr.u;
        out.pairs[i].at_time_s = times[static_cast<size_t>(p)];
        best_trial[i] = tr;
      }
    }
    return true;
  };
  auto out_of_time = [&]() { return std::chrono::steady_clock::now() > options.deadline; };
  for (int s = 0; s < options.samples && !out_of_time(); ++s) record(random_trial(), 0);

  // Line scans. The error is largest where an element's closest point is about to jump to its
  // other end (a capsule parallel to a face or an edge, tipping toward it): a thin ridge in q
  // that random states miss. Along the line q + s·u of joint space the element turns through
  // such configurations; scan it, coarsely in time.
  const int coarse = std::max(1, options.coarse_substeps);
  for (int l = 0; l < options.line_scans && !out_of_time(); ++l) {
    const Trial start = random_trial();
    double s_lo = -kInf, s_hi = kInf;
    for (size_t j = 0; j < n; ++j) {
      if (start.u[j] == 0.0) continue;
      const double a = (strict.lo[j] - start.q[j]) / start.u[j];
      const double b = (strict.hi[j] - start.q[j]) / start.u[j];
      s_lo = std::max(s_lo, std::min(a, b));
      s_hi = std::min(s_hi, std::max(a, b));
    }
    if (!(s_lo <= s_hi) || !std::isfinite(s_hi - s_lo)) continue;
    Trial tr = start;
    for (int i = 0; i <= options.line_points && !out_of_time(); ++i) {
      const double along = s_lo + (s_hi - s_lo) * i / std::max(1, options.line_points);
      for (size_t j = 0; j < n; ++j)
        tr.q[j] = std::clamp(start.q[j] + along * start.u[j], strict.lo[j], strict.hi[j]);
      record(tr, coarse);
    }
  }

  // Then a local adversarial search per pair: perturb its worst state (q, one sign of u).
  std::normal_distribution<double> perturb(0.0, 0.05);
  for (size_t i = 0; i < out.pairs.size() && !out_of_time(); ++i) {
    if (best_trial[i].q.empty()) continue;
    record(best_trial[i], 0);  // the line scan's best, densely in time
    for (int step = 0; step < options.adversarial_steps && !out_of_time(); ++step) {
      Trial next = best_trial[i];
      for (size_t j = 0; j < n; ++j)
        next.q[j] = std::clamp(next.q[j] + perturb(rng), strict.lo[j], strict.hi[j]);
      const size_t flip = static_cast<size_t>(rng() % n);
      if (unit(rng) < 0.5) next.u[flip] = -next.u[flip];
      for (size_t j = 0; j < n; ++j)
        next.qd[j] =
            std::clamp(std::clamp(next.qd[j], next.u[j] - box.band[j], next.u[j] + box.band[j]),
                       -box.v[j], box.v[j]);
      record(next, 0);
    }
  }
  if (out_of_time()) incomplete("the sampling stopped at the deadline");

  for (const PairValidity& pv : out.pairs) {
    out.required_envelope_m = std::max(out.required_envelope_m, pv.required_envelope_m);
    out.largest_dt_s = std::min(out.largest_dt_s, pv.largest_dt_s);
  }
  return out;
}

}  // namespace ccert::reachability
