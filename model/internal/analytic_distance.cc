#include "model/internal/analytic_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ccert::model::internal {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// Below this core separation [m] the direction of the closest points is ill-defined and the
// penetration depth of two segment-cored shapes has no closed form: FCL (EPA) takes over.
constexpr double kCoreContact = 1e-9;

int Rank(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::kSphere:
      return 0;
    case ShapeKind::kCapsule:
      return 1;
    case ShapeKind::kBox:
      return 2;
    case ShapeKind::kCylinder:
      return 3;
    case ShapeKind::kMesh:
      return 4;
    case ShapeKind::kHalfSpace:
      return 5;
  }
  return 6;
}

// A unit vector orthogonal to `axis` (unit).
Vector3d AnyOrthogonal(const Vector3d& axis) {
  const Vector3d trial = std::abs(axis.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  return (trial - trial.dot(axis) * axis).normalized();
}

// Two "rounded points": core points p (shape 1) and q (shape 2) at distance > 0 with radii.
void RoundedPoints(const Vector3d& p, double r1, const Vector3d& q, double r2,
                   const Vector3d& fallback_normal, RawDistance* out) {
  const Vector3d pq = q - p;
  const double delta = pq.norm();
  const Vector3d n = delta > 0.0 ? Vector3d(pq / delta) : fallback_normal;
  out->distance = delta - r1 - r2;
  out->normal = n;
  out->a = p + r1 * n;
  out->b = q - r2 * n;
}

// Capsule core segment in world coordinates: start point and direction (end − start).
void CapsuleSegment(const Shape& capsule, const Isometry3d& pose, Vector3d* start,
                    Vector3d* direction) {
  const Vector3d axis = pose.linear().col(2);
  *start = pose.translation() - 0.5 * capsule.length * axis;
  *direction = capsule.length * axis;
}

// Signed distance of point p (box coordinates) to the box [−half, half]; q the nearest
// boundary point and n the direction in which moving p decreases the signed distance.
double PointBoxLocal(const Vector3d& p, const Vector3d& half, Vector3d* q, Vector3d* n) {
  const Vector3d clamped = p.cwiseMax(-half).cwiseMin(half);
  const Vector3d diff = clamped - p;
  const double outside = diff.norm();
  if (outside > 0.0) {
    *q = clamped;
    *n = diff / outside;
    return outside;
  }
  int axis = 0;
  double depth = half(0) - std::abs(p(0));
  for (int i = 1; i < 3; ++i) {
    const double d = half(i) - std::abs(p(i));
    if (d < depth) {
      depth = d;
      axis = i;
    }
  }
  const double sign = p(axis) >= 0.0 ? 1.0 : -1.0;
  *q = p;
  (*q)(axis) = sign * half(axis);
  *n = Vector3d::Zero();
  (*n)(axis) = -sign;
  return -depth;
}

// Same for a cylinder of `radius`, half-length `half_length` along z.
double PointCylinderLocal(const Vector3d& p, double radius, double half_length, Vector3d* q,
                          Vector3d* n) {
  const double rho = std::hypot(p.x(), p.y());
  if (rho > radius || std::abs(p.z()) > half_length) {
    const double s = rho > radius ? radius / rho : 1.0;
    *q = Vector3d(p.x() * s, p.y() * s, std::clamp(p.z(), -half_length, half_length));
    const Vector3d diff = *q - p;
    const double outside = diff.norm();
    *n = diff / outside;
    return outside;
  }
  const double radial_depth = radius - rho;
  const double axial_depth = half_length - std::abs(p.z());
  if (radial_depth < axial_depth) {
    const Vector3d e = rho > 0.0 ? Vector3d(p.x() / rho, p.y() / rho, 0.0) : Vector3d::UnitX();
    *q = Vector3d(radius * e.x(), radius * e.y(), p.z());
    *n = -e;
    return -radial_depth;
  }
  const double sign = p.z() >= 0.0 ? 1.0 : -1.0;
  *q = Vector3d(p.x(), p.y(), sign * half_length);
  *n = Vector3d(0.0, 0.0, -sign);
  return -axial_depth;
}

void HalfSpaceWorld(const Shape& half_space, const Isometry3d& pose, Vector3d* normal,
                    double* offset) {
  *normal = pose.linear() * half_space.normal;
  *offset = half_space.offset + normal->dot(pose.translation());
}

// Shape 1 given by its deepest point `p` towards the half-space and its core radius.
void AgainstHalfSpace(const Vector3d& p, double radius, const Vector3d& normal, double offset,
                      RawDistance* out) {
  const double core = normal.dot(p) - offset;
  out->distance = core - radius;
  out->normal = -normal;
  out->a = p - radius * normal;
  out->b = p - core * normal;
}

// Closest point of triangle (a, b, c) to p (Voronoi regions of vertices, edges, face).
Vector3d ClosestPointOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                                const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = va + vb + vc;
  if (!(denom > 0.0)) return a;  // degenerate triangle: its vertex regions cover it
  return a + ab * (vb / denom) + ac * (vc / denom);
}

// Solid angle of triangle (a, b, c) seen from the origin (Van Oosterom–Strackee).
double SolidAngle(const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double numerator = a.dot(b.cross(c));
  const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2.0 * std::atan2(numerator, denominator);
}

// Sphere against a triangle mesh taken as the solid it bounds: distance to the nearest
// triangle, negative (with the depth of the centre) when the centre is inside by winding
// number (|w| > 1/2; meaningful for closed meshes).
bool SphereMesh(const Shape& sphere, const Isometry3d& x1, const Shape& mesh, const Isometry3d& x2,
                RawDistance* out) {
  if (mesh.mesh_triangles.empty()) return false;
  const Vector3d c = x2.inverse() * x1.translation();  // sphere centre, mesh coordinates
  double best = std::numeric_limits<double>::infinity();
  Vector3d nearest = Vector3d::Zero();
  double winding = 0.0;
  for (const Eigen::Vector3i& t : mesh.mesh_triangles) {
    const Vector3d& a = mesh.mesh_vertices[static_cast<size_t>(t(0))];
    const Vector3d& b = mesh.mesh_vertices[static_cast<size_t>(t(1))];
    const Vector3d& v = mesh.mesh_vertices[static_cast<size_t>(t(2))];
    const Vector3d q = ClosestPointOnTriangle(c, a, b, v);
    const double d2 = (q - c).squaredNorm();
    if (d2 < best) {
      best = d2;
      nearest = q;
    }
    winding += SolidAngle(a - c, b - c, v - c);
  }
  const double distance = std::sqrt(best);
  if (!(distance > kCoreContact)) return false;  // centre on the surface: no direction
  const bool inside = std::abs(winding) > 2.0 * 3.14159265358979323846;  // |w| > 1/2
  const Vector3d q = x2 * nearest;
  const Vector3d centre = x1.translation();
  const Vector3d towards = (q - centre) / distance;
  if (!inside) {
    RoundedPoints(centre, sphere.radius, q, 0.0, towards, out);
    return true;
  }
  // Inside: leave through the nearest surface point; deepening is moving away from it.
  out->distance = -distance - sphere.radius;
  out->normal = -towards;
  out->a = centre - sphere.radius * towards;
  out->b = q;
  return true;
}

bool SphereSphere(const Shape& s1, const Isometry3d& x1, const Shape& s2, const Isometry3d& x2,
                  RawDistance* out) {
  RoundedPoints(x1.translation(), s1.radius, x2.translation(), s2.radius, Vector3d::UnitX(), out);
  return true;
}

bool SphereCapsule(const Shape& sphere, const Isometry3d& x1, const Shape& capsule,
                   const Isometry3d& x2, RawDistance* out) {
  Vector3d start, direction;
  CapsuleSegment(capsule, x2, &start, &direction);
  const Vector3d c = x1.translation();
  const double len2 = direction.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((c - start).dot(direction) / len2, 0.0, 1.0) : 0.0;
  const Vector3d q = start + t * direction;
  RoundedPoints(c, sphere.radius, q, capsule.radius, AnyOrthogonal(x2.linear().col(2)), out);
  return true;
}

bool SphereBox(const Shape& sphere, const Isometry3d& x1, const Shape& box, const Isometry3d& x2,
               RawDistance* out) {
  const Vector3d c = x1.translation();
  const Vector3d p = x2.inverse() * c;
  Vector3d q, n;
  const double sd = PointBoxLocal(p, 0.5 * box.size, &q, &n);
  out->distance = sd - sphere.radius;
  out->normal = x2.linear() * n;
  out->a = c + sphere.radius * out->normal;
  out->b = x2 * q;
  return true;
}

bool SphereCylinder(const Shape& sphere, const Isometry3d& x1, const Shape& cylinder,
                    const Isometry3d& x2, RawDistance* out) {
  const Vector3d c = x1.translation();
  const Vector3d p = x2.inverse() * c;
  Vector3d q, n;
  const double sd = PointCylinderLocal(p, cylinder.radius, 0.5 * cylinder.length, &q, &n);
  out->distance = sd - sphere.radius;
  out->normal = x2.linear() * n;
  out->a = c + sphere.radius * out->normal;
  out->b = x2 * q;
  return true;
}

bool SphereHalfSpace(const Shape& sphere, const Isometry3d& x1, const Shape& half_space,
                     const Isometry3d& x2, RawDistance* out) {
  Vector3d normal;
  double offset;
  HalfSpaceWorld(half_space, x2, &normal, &offset);
  AgainstHalfSpace(x1.translation(), sphere.radius, normal, offset, out);
  return true;
}

bool CapsuleCapsule(const Shape& c1, const Isometry3d& x1, const Shape& c2, const Isometry3d& x2,
                    RawDistance* out) {
  Vector3d p0, u, q0, v, p, q;
  CapsuleSegment(c1, x1, &p0, &u);
  CapsuleSegment(c2, x2, &q0, &v);
  ClosestPointsSegmentSegment(p0, u, q0, v, &p, &q);
  if ((q - p).norm() <= kCoreContact) return false;
  RoundedPoints(p, c1.radius, q, c2.radius, Vector3d::UnitX(), out);
  return true;
}

bool CapsuleBox(const Shape& capsule, const Isometry3d& x1, const Shape& box, const Isometry3d& x2,
                RawDistance* out) {
  Vector3d start, direction;
  CapsuleSegment(capsule, x1, &start, &direction);
  const Isometry3d inverse = x2.inverse();
  const Vector3d p0 = inverse * start;
  const Vector3d d = inverse.linear() * direction;
  const Vector3d half = 0.5 * box.size;
  double t = 0.0;
  const double squared = SegmentBoxSquaredDistance(p0, d, half, &t);
  if (squared <= kCoreContact * kCoreContact) return false;
  const Vector3d p_local = p0 + t * d;
  const Vector3d q_local = p_local.cwiseMax(-half).cwiseMin(half);
  RoundedPoints(x2 * p_local, capsule.radius, x2 * q_local, 0.0, Vector3d::UnitX(), out);
  return true;
}

bool CapsuleHalfSpace(const Shape& capsule, const Isometry3d& x1, const Shape& half_space,
                      const Isometry3d& x2, RawDistance* out) {
  Vector3d normal;
  double offset;
  HalfSpaceWorld(half_space, x2, &normal, &offset);
  Vector3d start, direction;
  CapsuleSegment(capsule, x1, &start, &direction);
  const double slope = normal.dot(direction);
  // The lower end; the middle of the segment when it is parallel to the boundary.
  const Vector3d p = slope > 0.0   ? start
                     : slope < 0.0 ? Vector3d(start + direction)
                                   : Vector3d(start + 0.5 * direction);
  AgainstHalfSpace(p, capsule.radius, normal, offset, out);
  return true;
}

bool BoxHalfSpace(const Shape& box, const Isometry3d& x1, const Shape& half_space,
                  const Isometry3d& x2, RawDistance* out) {
  Vector3d normal;
  double offset;
  HalfSpaceWorld(half_space, x2, &normal, &offset);
  Vector3d p = x1.translation();
  for (int i = 0; i < 3; ++i) {
    const Vector3d axis = x1.linear().col(i);
    const double slope = normal.dot(axis);
    if (slope > 0.0) p -= 0.5 * box.size(i) * axis;
    if (slope < 0.0) p += 0.5 * box.size(i) * axis;
  }
  AgainstHalfSpace(p, 0.0, normal, offset, out);
  return true;
}

bool CylinderHalfSpace(const Shape& cylinder, const Isometry3d& x1, const Shape& half_space,
                       const Isometry3d& x2, RawDistance* out) {
  Vector3d normal;
  double offset;
  HalfSpaceWorld(half_space, x2, &normal, &offset);
  const Vector3d axis = x1.linear().col(2);
  const double slope = normal.dot(axis);
  Vector3d p = x1.translation();
  if (slope > 0.0) p -= 0.5 * cylinder.length * axis;
  if (slope < 0.0) p += 0.5 * cylinder.length * axis;
  const Vector3d radial = normal - slope * axis;
  const double radial_norm = radial.norm();
  if (radial_norm > 0.0) p -= cylinder.radius * radial / radial_norm;
  AgainstHalfSpace(p, 0.0, normal, offset, out);
  return true;
}

bool MeshHalfSpace(const Shape& mesh, const Isometry3d& x1, const Shape& half_space,
                   const Isometry3d& x2, RawDistance* out) {
  if (mesh.mesh_vertices.empty()) return false;
  Vector3d normal;
  double offset;
  HalfSpaceWorld(half_space, x2, &normal, &offset);
  // Only vertices used by a triangle count.
  double best = std::numeric_limits<double>::infinity();
  Vector3d best_point = Vector3d::Zero();
  for (const Eigen::Vector3i& triangle : mesh.mesh_triangles) {
    for (int k = 0; k < 3; ++k) {
      const Vector3d p = x1 * mesh.mesh_vertices[static_cast<size_t>(triangle(k))];
      const double value = normal.dot(p);
      if (value < best) {
        best = value;
        best_point = p;
      }
    }
  }
  if (!std::isfinite(best)) return false;
  AgainstHalfSpace(best_point, 0.0, normal, offset, out);
  return true;
}

// Shape 1 has the lower rank.
bool Canonical(const Shape& s1, const Isometry3d& x1, const Shape& s2, const Isometry3d& x2,
               RawDistance* out) {
  using K = ShapeKind;
  const K k1 = s1.kind;
  const K k2 = s2.kind;
  if (k1 == K::kSphere) {
    switch (k2) {
      case K::kSphere:
        return SphereSphere(s1, x1, s2, x2, out);
      case K::kCapsule:
        return SphereCapsule(s1, x1, s2, x2, out);
      case K::kBox:
        return SphereBox(s1, x1, s2, x2, out);
      case K::kCylinder:
        return SphereCylinder(s1, x1, s2, x2, out);
      case K::kHalfSpace:
        return SphereHalfSpace(s1, x1, s2, x2, out);
      case K::kMesh:
        return SphereMesh(s1, x1, s2, x2, out);
    }
  }
  if (k1 == K::kCapsule) {
    switch (k2) {
      case K::kCapsule:
        return CapsuleCapsule(s1, x1, s2, x2, out);
      case K::kBox:
        return CapsuleBox(s1, x1, s2, x2, out);
      case K::kHalfSpace:
        return CapsuleHalfSpace(s1, x1, s2, x2, out);
      default:
        return false;
    }
  }
  if (k2 == K::kHalfSpace) {
    switch (k1) {
      case K::kBox:
        return BoxHalfSpace(s1, x1, s2, x2, out);
      case K::kCylinder:
        return CylinderHalfSpace(s1, x1, s2, x2, out);
      case K::kMesh:
        return MeshHalfSpace(s1, x1, s2, x2, out);
      default:
        return false;
    }
  }
  return false;
}

}  // namespace

bool HasAnalyticDistance(ShapeKind kind1, ShapeKind kind2) {
  using K = ShapeKind;
  if (Rank(kind1) > Rank(kind2)) std::swap(kind1, kind2);
  if (kind1 == K::kHalfSpace) return false;
  if (kind2 == K::kHalfSpace) return true;
  if (kind1 == K::kSphere) return true;
  if (kind1 == K::kCapsule) return kind2 == K::kCapsule || kind2 == K::kBox;
  return false;
}

bool AnalyticDistance(const Shape& shape1, const Isometry3d& pose1, const Shape& shape2,
                      const Isometry3d& pose2, RawDistance* out) {
  if (Rank(shape1.kind) <= Rank(shape2.kind)) return Canonical(shape1, pose1, shape2, pose2, out);
  if (!Canonical(shape2, pose2, shape1, pose1, out)) return false;
  std::swap(out->a, out->b);
  out->normal = -out->normal;
  return true;
}

void ClosestPointsSegmentSegment(const Vector3d& p0, const Vector3d& u, const Vector3d& q0,
                                 const Vector3d& v, Vector3d* closest_p, Vector3d* closest_q) {
  const Vector3d r = p0 - q0;
  const double a = u.squaredNorm();
  const double e = v.squaredNorm();
  const double f = v.dot(r);
  double s = 0.0;
  double t = 0.0;
  if (a <= 0.0 && e <= 0.0) {
    s = t = 0.0;
  } else if (a <= 0.0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = u.dot(r);
    if (e <= 0.0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = u.dot(v);
      const double denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  *closest_p = p0 + s * u;
  *closest_q = q0 + t * v;
}

double SegmentBoxSquaredDistance(const Vector3d& p0, const Vector3d& d, const Vector3d& half,
                                 double* t_min) {
  auto squared_at = [&](double t) {
    double sum = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double x = p0(i) + t * d(i);
      const double excess = std::max(0.0, std::abs(x) - half(i));
      sum += excess * excess;
    }
    return sum;
  };
  // Breakpoints where the segment crosses a face plane: the squared distance is one
  // quadratic between consecutive breakpoints, convex overall.
  double breaks[8];
  int count = 0;
  breaks[count++] = 0.0;
  breaks[count++] = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (d(i) == 0.0) continue;
    for (double sign : {-1.0, 1.0}) {
      const double t = (sign * half(i) - p0(i)) / d(i);
      if (t > 0.0 && t < 1.0) breaks[count++] = t;
    }
  }
  for (int i = 1; i < count; ++i) {  // insertion sort of at most 8 values
    const double value = breaks[i];
    int j = i;
    for (; j > 0 && breaks[j - 1] > value; --j) breaks[j] = breaks[j - 1];
    breaks[j] = value;
  }
  double best_t = 0.0;
  double best = squared_at(0.0);
  const double at_one = squared_at(1.0);
  if (at_one < best) {
    best = at_one;
    best_t = 1.0;
  }
  for (int k = 0; k + 1 < count; ++k) {
    const double ta = breaks[k];
    const double tb = breaks[k + 1];
    if (!(tb > ta)) continue;
    const double tm = 0.5 * (ta + tb);
    double quad = 0.0;
    double lin = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double x = p0(i) + tm * d(i);
      if (x > half(i)) {
        quad += d(i) * d(i);
        lin += 2.0 * d(i) * (p0(i) - half(i));
      } else if (x < -half(i)) {
        quad += d(i) * d(i);
        lin += 2.0 * d(i) * (p0(i) + half(i));
      }
    }
    const double t = quad > 0.0 ? std::clamp(-lin / (2.0 * quad), ta, tb) : ta;
    const double value = squared_at(t);
    if (value < best) {
      best = value;
      best_t = t;
    }
  }
  *t_min = best_t;
  return best;
}

}  // namespace ccert::model::internal
