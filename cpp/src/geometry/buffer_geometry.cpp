#include "windres/geometry/buffer_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/collision.h>

namespace windres {

namespace {

using Poly2 = std::vector<Eigen::Vector2d>;

// Keep the part of a closed polygon loop (3D vertices) with sign * (z - level) >= 0.
std::vector<Eigen::Vector3d> clip_z(const std::vector<Eigen::Vector3d>& loop, double level, double sign) {
  std::vector<Eigen::Vector3d> out;
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = loop[i];
    const Eigen::Vector3d& q = loop[(i + 1) % n];
    const double dp = sign * (p.z() - level), dq = sign * (q.z() - level);
    if (dp >= 0) out.push_back(p);
    if ((dp >= 0) != (dq >= 0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
  }
  return out;
}

double dist_origin_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0 ? std::clamp(-a.dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + s * d).norm();
}

// Distance from the origin to a convex polygon given as a loop (possibly degenerate).
double dist_origin_polygon(const Poly2& poly) {
  if (poly.empty()) return std::numeric_limits<double>::infinity();
  if (poly.size() == 1) return poly[0].norm();
  double area2 = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& p = poly[i];
    const auto& q = poly[(i + 1) % poly.size()];
    area2 += p.x() * q.y() - p.y() * q.x();
  }
  // Inside test only for polygons of real area; a sliver is within rounding of its edges anyway.
  if (std::abs(area2) > 1e-12) {
    bool inside = true;
    for (std::size_t i = 0; i < poly.size() && inside; ++i) {
      const auto& p = poly[i];
      const auto& q = poly[(i + 1) % poly.size()];
      const double cross = (q - p).x() * (-p).y() - (q - p).y() * (-p).x();
      if ((area2 > 0 ? cross : -cross) < -1e-12) inside = false;
    }
    if (inside) return 0.0;
  }
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i)
    d = std::min(d, dist_origin_segment(poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

}  // namespace

bool swept_cylinders_overlap(const SweptFrustum& x, const SweptFrustum& y) {
  // x ∩ y ≠ ∅ iff 0 ∈ (seg_x ⊖ seg_y) ⊕ (C_x ⊖ C_y): the parallelogram of centre differences must
  // meet the vertical cylinder of radius r_x + r_y over the reflected z range.
  const double r = x.shape.r_top + y.shape.r_top;
  const double z_lo = -(x.shape.z_top - y.shape.z_bottom), z_hi = -(x.shape.z_bottom - y.shape.z_top);
  const Eigen::Vector3d base = x.a - y.a, dx = x.b - x.a, dy = y.b - y.a;
  std::vector<Eigen::Vector3d> loop{base, base + dx, base + dx - dy, base - dy};
  loop = clip_z(clip_z(loop, z_lo, 1.0), z_hi, -1.0);
  Poly2 flat;
  for (const auto& p : loop) flat.emplace_back(p.x(), p.y());
  return dist_origin_polygon(flat) <= r;
}

Polytope frustum_polytope(const Frustum& f, const Eigen::Vector3d& c, int sides) {
  Polytope p;
  const double grow = 1.0 / std::cos(std::numbers::pi / sides);  // circumscribe the circles
  for (int ring = 0; ring < 2; ++ring) {
    const double z = ring == 0 ? f.z_bottom : f.z_top;
    const double r = (ring == 0 ? f.r_bottom : f.r_top) * grow;
    for (int k = 0; k < sides; ++k) {
      const double a = 2.0 * std::numbers::pi * k / sides;
      p.vertices.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a), c.z() + z);
    }
  }
  std::vector<int> bottom, top;
  for (int k = 0; k < sides; ++k) {
    bottom.push_back(sides - 1 - k);  // seen from below: clockwise in xy
    top.push_back(sides + k);
    const int k1 = (k + 1) % sides;
    p.faces.push_back({k, k1, sides + k1, sides + k});
  }
  p.faces.push_back(bottom);
  p.faces.push_back(top);
  return p;
}

namespace {

Eigen::Vector3d face_normal(const Polytope& p, const std::vector<int>& f) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();  // Newell's method: robust for any planar loop
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Eigen::Vector3d& a = p.vertices[f[i]];
    const Eigen::Vector3d& b = p.vertices[f[(i + 1) % f.size()]];
    n += Eigen::Vector3d((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                         (a.x() - b.x()) * (a.y() + b.y()));
  }
  return n;
}

}  // namespace

Polytope sweep(const Polytope& p, const Eigen::Vector3d& d) {
  if (d.norm() < 1e-12) return p;
  const int nv = static_cast<int>(p.vertices.size());
  Polytope out;
  out.vertices = p.vertices;
  for (const auto& v : p.vertices) out.vertices.push_back(v + d);
  std::vector<bool> front(p.faces.size());
  std::map<std::pair<int, int>, int> edge_face;  // directed edge -> face
  for (std::size_t f = 0; f < p.faces.size(); ++f) {
    front[f] = face_normal(p, p.faces[f]).dot(d) >= 0.0;
    const auto& face = p.faces[f];
    for (std::size_t i = 0; i < face.size(); ++i)
      edge_face[{face[i], face[(i + 1) % face.size()]}] = static_cast<int>(f);
    std::vector<int> g = face;
    if (front[f])
      for (int& i : g) i += nv;
    out.faces.push_back(g);
  }
  // Silhouette: an edge u->v of a back face whose twin v->u lies in a front face.
  for (const auto& [edge, f] : edge_face) {
    if (front[f]) continue;
    auto twin = edge_face.find({edge.second, edge.first});
    if (twin == edge_face.end() || !front[twin->second]) continue;
    out.faces.push_back({edge.second, edge.first, edge.first + nv, edge.second + nv});
  }
  return out;
}

Eigen::Vector3d stopping_point(const DroneProfile& profile, const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  const double speed = v.norm();
  if (speed <= 0.0) return p;
  return p + v / speed * profile.stopping_distance(v);
}

BufferShape::BufferShape(const VerticalSolid& solid, const Eigen::Vector3d& a, const Eigen::Vector3d& b, int sides,
                         bool cylinders_only)
    : sides_(sides), cylinders_only_(cylinders_only) {
  for (const Frustum& f : solid.parts()) {
    parts_.push_back(SweptFrustum{f, a, b});
    const double r = f.max_radius();
    for (const Eigen::Vector3d& c : {a, b}) {
      bounds_.extend(Eigen::Vector3d(c.x() - r, c.y() - r, c.z() + f.z_bottom));
      bounds_.extend(Eigen::Vector3d(c.x() + r, c.y() + r, c.z() + f.z_top));
    }
  }
}

BufferShape BufferShape::safety(const DroneProfile& profile, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                                int sides) {
  return BufferShape(profile.safety_shape(), p, stopping_point(profile, p, v), sides, true);
}

BufferShape BufferShape::wind(const DroneProfile& profile, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                              int sides) {
  return BufferShape(profile.wind_shape(v.norm()), p, stopping_point(profile, p, v), sides, false);
}

BufferShape BufferShape::swept(const VerticalSolid& solid, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               bool cylinders_only, int sides) {
  return BufferShape(solid, a, b, sides, cylinders_only);
}

const std::vector<std::shared_ptr<fcl::CollisionObject<double>>>& BufferShape::fcl_objects() const {
  if (!objects_.empty() || parts_.empty()) return objects_;
  for (const SweptFrustum& part : parts_) {
    const Polytope poly = sweep(frustum_polytope(part.shape, part.a, sides_), part.b - part.a);
    auto vertices = std::make_shared<std::vector<fcl::Vector3<double>>>(poly.vertices.begin(), poly.vertices.end());
    auto faces = std::make_shared<std::vector<int>>();
    for (const auto& f : poly.faces) {
      faces->push_back(static_cast<int>(f.size()));
      faces->insert(faces->end(), f.begin(), f.end());
    }
    auto convex = std::make_shared<fcl::Convex<double>>(vertices, static_cast<int>(poly.faces.size()), faces);
    objects_.push_back(std::make_shared<fcl::CollisionObject<double>>(convex));
  }
  return objects_;
}

namespace {

// The part as a vertical cylinder of `radius` over its heights, swept along the same segment.
SweptFrustum as_cylinder(const SweptFrustum& part, double radius) {
  SweptFrustum c = part;
  c.shape.r_bottom = c.shape.r_top = radius;
  return c;
}

// Does some part of xs meet some part of ys, each replaced by its cylinder `radius(part)`?
template <class Radius>
bool cylinders_meet(const std::vector<SweptFrustum>& xs, const std::vector<SweptFrustum>& ys, Radius radius) {
  for (const auto& x : xs)
    for (const auto& y : ys)
      if (swept_cylinders_overlap(as_cylinder(x, radius(x)), as_cylinder(y, radius(y)))) return true;
  return false;
}

}  // namespace

bool BufferShape::overlaps(const BufferShape& other) const {
  if (!bounds_.intersects(other.bounds_)) return false;
  if (cylinders_only_ && other.cylinders_only_) {
    for (const auto& x : parts_)
      for (const auto& y : other.parts_)
        if (swept_cylinders_overlap(x, y)) return true;
    return false;
  }
  // Each polytope lies between its part's inscribed cylinder and the cylinder around its rings'
  // polygons (all swept alike): where those decide, building FCL's convex objects (most of a
  // validation's time) is not needed.
  const double grow = 1.0 / std::cos(std::numbers::pi / std::min(sides_, other.sides_));
  if (!cylinders_meet(parts_, other.parts_, [&](const SweptFrustum& p) { return p.shape.max_radius() * grow; }))
    return false;
  const auto inner = [](const SweptFrustum& p) { return std::min(p.shape.r_bottom, p.shape.r_top); };
  if (cylinders_meet(parts_, other.parts_, inner)) return true;
  return overlaps_fcl(other);
}

bool BufferShape::overlaps_fcl(const BufferShape& other) const {
  if (!bounds_.intersects(other.bounds_)) return false;
  fcl::CollisionRequest<double> request;
  for (const auto& x : fcl_objects()) {
    for (const auto& y : other.fcl_objects()) {
      fcl::CollisionResult<double> result;
      if (fcl::collide(x.get(), y.get(), request, result) > 0) return true;
    }
  }
  return false;
}

}  // namespace windres
