// Collision geometry of a robot and its world-fixed obstacles: signed distances with
// nearest points, the obstacle-avoidance rows J_AB of F_O (DESIGN.md §2, eq 22), boolean
// collision and a sound continuous-collision check between two configurations.
// Immutable CollisionScene + mutable GeometryWorkspace (as RobotModel/KinematicsWorkspace).
// Depends on model/robot_model.h and model/kinematics.h; FCL stays in model/internal/.
#pragma once

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "model/diagnostics.h"
#include "model/kinematics.h"
#include "model/robot_model.h"
#include "model/shape.h"

namespace ccert::model {

/// A world-fixed obstacle: `element.origin` places the shape in the world frame. Any shape
/// kind (box, sphere, cylinder, capsule, half-space, mesh).
struct Obstacle {
  std::string name;
  CollisionElement element;
};

/// One (robot link, obstacle) pair: indices into RobotModel::links() and
/// CollisionScene::obstacles().
struct LinkObstaclePair {
  int link = -1;
  int obstacle = -1;
};

struct SceneOptions {
  /// Pairs left out of every query, as (link name, obstacle name). Unknown names are
  /// diagnostics.
  std::vector<std::pair<std::string, std::string>> excluded_pairs;
};

class GeometryWorkspace;

/// The robot's collision elements and the obstacles, turned once into collision-library
/// geometry. Pairs: one per (link with at least one collision element, obstacle), links in
/// index order, obstacles in the order given, minus SceneOptions::excluded_pairs. A link's
/// distance to an obstacle is the minimum over its collision elements. Copies share the
/// immutable data; a scene may be used from several threads, each with its own workspace.
class CollisionScene {
 public:
  /// Builds the scene. The robot model is copied. Mesh elements (of links or obstacles) whose
  /// triangles are not loaded yet are loaded here with LoadMeshes (model/mesh_loader.h); the
  /// URDF loader normally loads them already. Diagnostics (at the element's `where`):
  /// non-positive or non-finite sizes, radii, lengths; a half-space normal that is zero or not
  /// finite (a non-unit one is normalised, its offset scaled alike); a half-space on a robot
  /// link (only obstacles may be unbounded); an empty or unloadable mesh; a non-finite or
  /// non-rigid origin; empty or duplicate obstacle names; unknown names in excluded_pairs.
  static LoadResult<CollisionScene> Create(const RobotModel& robot, std::vector<Obstacle> obstacles,
                                           const SceneOptions& options = {});

  const RobotModel& robot() const;
  const std::vector<Obstacle>& obstacles() const;
  /// Index of the obstacle with that name, or -1.
  int FindObstacle(std::string_view name) const;
  const std::vector<LinkObstaclePair>& pairs() const;
  int num_pairs() const { return static_cast<int>(pairs().size()); }
  /// Links that have at least one collision element, in index order.
  const std::vector<int>& collision_links() const;
  /// Radius [m] of a ball around the link frame origin that contains every collision element
  /// of `link` (0 for a link without geometry).
  double LinkBoundingRadius(int link) const;

  /// Opaque internals (collision-library objects), for model/*.cc only.
  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  friend class GeometryWorkspace;
  explicit CollisionScene(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

/// Preallocated scratch for one scene: placed collision objects, Jacobian storage and a
/// kinematics workspace for continuous checks. Not shared between threads.
class GeometryWorkspace {
 public:
  explicit GeometryWorkspace(const CollisionScene& scene);
  ~GeometryWorkspace();
  GeometryWorkspace(GeometryWorkspace&&) noexcept;
  GeometryWorkspace& operator=(GeometryWorkspace&&) noexcept;
  GeometryWorkspace(const GeometryWorkspace&) = delete;
  GeometryWorkspace& operator=(const GeometryWorkspace&) = delete;

  /// Opaque internals, for model/*.cc only.
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// How a pair's distance was obtained.
enum class DistanceMethod {
  kAnalytic,  // closed form (see ComputeDistances): exact up to rounding
  kFcl,       // FCL GJK/EPA: minimum of GST_LIBCCD and GST_INDEP, not guaranteed
  kCulled,    // not computed: `distance` is only a lower bound > DistanceRequest::cull_distance
};

struct DistanceRequest {
  /// Pairs whose cheap lower bound (bounding ball of each link element against the obstacle's
  /// bounding box) exceeds this [m] are not computed and reported as kCulled. Infinity (the
  /// default) computes every pair exactly.
  double cull_distance = std::numeric_limits<double>::infinity();
};

/// Distance of one (link, obstacle) pair.
struct PairDistance {
  /// Signed distance [m]: > 0 separated, < 0 penetrating (−penetration depth). For kCulled a
  /// lower bound on the true distance, never an estimate. NaN when FCL gave no usable result
  /// (not seen for valid shapes; callers must treat it as "unknown", never as far).
  double distance = 0.0;
  /// Nearest points [m], world frame: A on the link, B on the obstacle (the deepest points
  /// when penetrating). NaN for kCulled.
  Eigen::Vector3d point_a = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d point_b = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// Unit approach direction n_AB: moving the link point A by a small displacement v changes
  /// the distance by −n_AB·v. Equals (B − A)/|B − A| when separated. Zero when undefined
  /// (exact touching with no contact normal) and for kCulled.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  /// Index into links()[link].collisions of the element nearest the obstacle (-1 if culled).
  int link_element = -1;
  DistanceMethod method = DistanceMethod::kCulled;
};

struct DistanceResult {
  DistanceResult() = default;
  /// Allocates one entry per pair of `scene`.
  explicit DistanceResult(const CollisionScene& scene);
  std::vector<PairDistance> pairs;  // same order as CollisionScene::pairs()
  /// Smallest `distance` over the pairs [m] (+inf when there is no pair) and its pair index.
  double min_distance = std::numeric_limits<double>::infinity();
  int closest_pair = -1;
};

/// Signed distance of every pair at the link poses in `kinematics` (call ComputeLinkPoses
/// first). Does not allocate.
///
/// Accuracy. Closed forms (kAnalytic, exact up to rounding, ~1e-15 relative) for sphere–
/// sphere, sphere–box, sphere–cylinder, sphere–capsule, sphere–mesh (the mesh as the solid it
/// bounds, inside by winding number: meaningful for closed meshes; O(triangles)),
/// capsule–capsule, capsule–box, and sphere, box, capsule, cylinder or mesh against a
/// half-space; in penetration too, except when the core segment of a capsule touches the
/// other shape (capsule–capsule, capsule–box) or a sphere centre lies on a mesh, which go to
/// FCL. Everything else (box–box, cylinder against box/capsule/cylinder/mesh, mesh against
/// box/capsule/mesh) is kFcl: collide() decides penetration (distance = −deepest contact
/// depth, A = B = the contact point); separated pairs take the minimum of FCL's GST_LIBCCD and
/// GST_INDEP distances (GJK tolerance 1e-10). FCL's own signed-distance path is not used: in
/// FCL 0.7 it aborts on an assertion for touching primitives. kFcl is what FCL gives: tests
/// show 1e-9 agreement on axis-aligned boxes and 1e-6 on exact box meshes, but DESIGN.md §7
/// reports errors of both solvers on other inputs, so kFcl distances are NOT guaranteed lower
/// bounds, and FCL penetration depths are approximate (their sign is reliable). Nearest points
/// that FCL returns inconsistent with its distance are reported as NaN (normal zero).
/// Throws std::invalid_argument when the workspaces or result do not belong to the scene.
void ComputeDistances(const CollisionScene& scene, const KinematicsWorkspace& kinematics,
                      const DistanceRequest& request, GeometryWorkspace* workspace,
                      DistanceResult* result);

/// As ComputeDistances, with one cull threshold per pair: `pair_cull_distance` has
/// num_pairs() entries in pairs() order, and pair i is culled (kCulled, `distance` a proved
/// lower bound > pair_cull_distance[i]) when that bound exceeds its threshold; −∞ culls a pair
/// always (only its lower bound is computed), +∞ never. The bound of each link element is
/// its bounding ball against the obstacle's bounding box or half-space and, for an element
/// whose distance would need FCL (a cylinder against a capsule, box or cylinder, …), also the
/// closed-form distance between shapes containing the two (a cylinder lies in the capsule
/// around its axis and in its 2r × 2r × L box), less 1e-10 m: no GJK. A positive bound is a
/// lower bound on the distance (up to rounding, ~1e-16 relative: equal to the distance for a
/// sphere against a box); a bound ≤ 0 bounds no penetration depth, so thresholds below 0
/// serve only to skip pairs whose distance is not needed. The pairs computed get exactly
/// what ComputeDistances without culling gives them. Pairs of links that no active
/// joint moves keep their exact distance (computed once by Create). Does not allocate.
/// Throws std::invalid_argument on a threshold count other than num_pairs() and as
/// ComputeDistances.
void ComputeDistancesCulledPerPair(const CollisionScene& scene,
                                   const KinematicsWorkspace& kinematics,
                                   std::span<const double> pair_cull_distance,
                                   GeometryWorkspace* workspace, DistanceResult* result);

/// The exact distance of pair `pair` alone at the poses in `kinematics` (what ComputeDistances
/// without culling writes for that pair, bit for bit): for a caller that culled the pair and
/// then needs its distance after all. Same accuracy as ComputeDistances. Does not allocate.
/// Throws std::invalid_argument on a pair index out of range and as ComputeDistances.
void ComputePairDistance(const CollisionScene& scene, const KinematicsWorkspace& kinematics,
                         int pair, GeometryWorkspace* workspace, PairDistance* result);

/// A lower bound on the distance of pair `pair` at the poses in `kinematics` [m], tighter
/// than the culling bound and without GJK: the minimum over the link's elements of the
/// element's closed-form distance where one exists (sphere, capsule, box pairs, …), else the
/// larger of its bounding-ball and hull bounds (see ComputeDistancesCulledPerPair). A value
/// > 0 bounds the distance from below (up to rounding, ~1e-16 relative); ≤ 0 bounds nothing.
/// Does not allocate. Throws std::invalid_argument on a pair index out of range and as
/// ComputeDistances.
double PairDistanceLowerBound(const CollisionScene& scene, const KinematicsWorkspace& kinematics,
                              int pair, GeometryWorkspace* workspace);

/// Lever arms of link `link` of `scene`: for each active joint (dof) j, a bound R_j on how
/// fast any point of the link's collision geometry moves per unit of q̇_j, over every
/// configuration within the joint limits: |ṗ| ≤ Σ_j R_j |q̇_j|. For a revolute joint,
/// R_j = the link's bounding radius + the norms of the joint-origin offsets from joint j down
/// to the link (every point of the link is within that distance of joint j's axis, whatever
/// the angles); for a prismatic joint R_j = 1; prismatic joints between j and the link add
/// max(|q_min|, |q_max|) of their limits (+∞ when unlimited). 0 for joints that do not move
/// the link. Sound over-approximation (exact arithmetic; callers inflate against rounding).
/// Throws std::out_of_range on a bad link index.
std::vector<double> LinkLeverArms(const CollisionScene& scene, int link);

/// F_O rows (eq 22): row i = n_ABᵀ · J_lin(A) for pair i, J_lin the linear point Jacobian of
/// the nearest point A rigidly attached to the link, so that along a motion q̇ the distance
/// changes as ḋ = −row·q̇ (J_AB·q̇ is the approach speed [m/s]; F_O is J_AB·u ≤ d/δt).
/// Exact given the nearest points (first order: the nearest point slides, which changes ḋ
/// only at second order for smooth convex contacts). `rows` must be num_pairs × num_dofs.
/// Rows of kCulled pairs and of pairs with a zero normal are set to zero; a caller that
/// needs them must not cull. `distances` must come from the same kinematics state.
/// Does not allocate. Throws std::invalid_argument on size mismatches.
void ComputeObstacleRows(const CollisionScene& scene, const KinematicsWorkspace& kinematics,
                         const DistanceResult& distances, GeometryWorkspace* workspace,
                         Eigen::Ref<Eigen::MatrixXd> rows);

struct CollisionRequest {
  /// A pair collides when its signed distance is < margin [m] (0: penetration only).
  double margin = 0.0;
};

struct CollisionResult {
  bool colliding = false;
  std::vector<int> colliding_pairs;  // indices into CollisionScene::pairs(), ascending
  DistanceResult distances;          // scratch, valid for the non-culled pairs
};

/// Which pairs have a signed distance < request.margin at the poses in `kinematics`. Same
/// accuracy as ComputeDistances (it culls at the margin, so culled pairs are proved apart).
/// Allocates only on first use of `result`.
void ComputeCollisions(const CollisionScene& scene, const KinematicsWorkspace& kinematics,
                       const CollisionRequest& request, GeometryWorkspace* workspace,
                       CollisionResult* result);

enum class MotionVerdict {
  kCollisionFree,  // proved (given the distance accuracy above) along the whole segment
  kColliding,      // a configuration with distance < clearance was found
  kUnknown,        // neither: see `reason`
};

/// Returns "collision_free", "colliding" or "unknown".
const char* MotionVerdictName(MotionVerdict verdict);

struct MotionRequest {
  /// Required clearance [m]: the motion is free when every pair keeps distance > clearance.
  double clearance = 0.0;
  /// Conservative advancement gives up making progress when a pair is within this [m] of the
  /// clearance; it then probes ahead for a penetration, else reports kUnknown.
  double stop_distance = 1e-6;
  /// Distance evaluations allowed per pair before reporting kUnknown.
  int max_iterations_per_pair = 100000;
};

struct MotionResult {
  MotionVerdict verdict = MotionVerdict::kUnknown;
  /// The motion is proved to keep every pair above the clearance for s in [0, free_until)
  /// (s = 0 at q0, 1 at q1); equals 1 for kCollisionFree.
  double free_until = 0.0;
  /// kColliding: a path parameter where some pair is below the clearance, so the first
  /// contact lies in [free_until, contact_time]. Meaningless for the other verdicts.
  double contact_time = 1.0;
  int pair = -1;  // the pair that collides at contact_time (kColliding) or is undecided
  Eigen::VectorXd contact_configuration;  // q at contact_time (kColliding)
  double contact_distance = 0.0;          // signed distance of `pair` there [m]
  std::string reason;                     // for kUnknown
  int distance_evaluations = 0;
};

/// Continuous collision check of the straight joint-space segment q(s) = q0 + s(q1 − q0),
/// s in [0, 1] (the path of one control period under zero-order-hold velocity), by
/// conservative advancement per pair. Soundness: for a point p rigidly attached to a link,
/// dp/ds = Σ_j J_j(q(s)) Δq_j with |J_j| = |a_j × (p − o_j)| ≤ |p − o_j| ≤ R_j for a revolute
/// joint j (o_j on its axis) and |J_j| = 1 for a prismatic one, where R_j bounds |p − o_j|
/// over the whole segment: the sum of the joint-origin offsets from joint j down to the link,
/// plus max(|q_k(0)|, |q_k(1)|) for each prismatic joint k in between, plus the link's
/// bounding radius. So every point of the link moves by at most
/// rate·|s' − s|, rate = Σ_j |Δq_j|·(R_j or 1), and the distance to a fixed obstacle is
/// 1-Lipschitz in that displacement: d(s') ≥ d(s) − rate·|s' − s|. Advancing s by
/// (d(s) − clearance)/rate therefore never skips a contact. The proof is as good as the
/// distances: exact for kAnalytic pairs, only as good as FCL for kFcl pairs (see
/// ComputeDistances). Endpoints count. Throws std::invalid_argument on wrong q sizes.
void CheckMotion(const CollisionScene& scene, const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                 const MotionRequest& request, GeometryWorkspace* workspace, MotionResult* result);

}  // namespace ccert::model
