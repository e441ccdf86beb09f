#pragma once
// Exact geometry of one drone's buffers at one instant (paper Sec. IV, docs/architecture.md section 2): the
// safety cylinder or the wind shape swept along the stopping segment p -> p + s(|v|, θ) v/|v|.
// Two tests: an analytic one for two swept vertical cylinders (safety vs safety), and FCL convex
// polytopes (circumscribed, so a superset) for anything involving the wind shape's cones.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include <fcl/narrowphase/collision_object.h>

#include "windres/geometry/drone_profile.hpp"

namespace windres {

// A vertical frustum swept with its centre along a -> b.
struct SweptFrustum {
  Frustum shape;  // relative to the moving centre
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
};

// Analytic exact test for two swept vertical cylinders (r_top == r_bottom for both).
bool swept_cylinders_overlap(const SweptFrustum& x, const SweptFrustum& y);

// Convex polytope with faces listed counter-clockwise seen from outside.
struct Polytope {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::vector<int>> faces;
};

// Frustum with `sides`-gon rings circumscribing its circles (a superset), centred at `centre`.
Polytope frustum_polytope(const Frustum& f, const Eigen::Vector3d& centre, int sides);
// Convex hull of p and p + d (p swept along d): back faces of p, front faces of p + d, and the
// silhouette edges extruded along d.
Polytope sweep(const Polytope& p, const Eigen::Vector3d& d);

// A buffer at one instant as FCL collision objects (one convex part per frustum of the shape).
class BufferShape {
 public:
  static BufferShape safety(const DroneProfile& profile, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                            int sides = 32);
  static BufferShape wind(const DroneProfile& profile, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                          int sides = 32);
  // Any solid swept with its centre along a -> b (e.g. a buffer's union over a time interval).
  static BufferShape swept(const VerticalSolid& solid, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           bool cylinders_only, int sides = 32);

  const std::vector<SweptFrustum>& parts() const { return parts_; }
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }
  // Exact for two safety buffers (analytic); FCL on circumscribed polytopes otherwise.
  bool overlaps(const BufferShape& other) const;
  bool overlaps_fcl(const BufferShape& other) const;  // always through FCL (cross-checked in tests)

 private:
  BufferShape(const VerticalSolid& solid, const Eigen::Vector3d& a, const Eigen::Vector3d& b, int sides,
              bool cylinders_only);
  const std::vector<std::shared_ptr<fcl::CollisionObject<double>>>& fcl_objects() const;  // built on first use

  std::vector<SweptFrustum> parts_;
  Eigen::AlignedBox3d bounds_;
  int sides_ = 32;
  bool cylinders_only_ = false;
  mutable std::vector<std::shared_ptr<fcl::CollisionObject<double>>> objects_;
};

// The stopping segment of a drone at position p with velocity v: returns its far end.
Eigen::Vector3d stopping_point(const DroneProfile& profile, const Eigen::Vector3d& p, const Eigen::Vector3d& v);

}  // namespace windres
