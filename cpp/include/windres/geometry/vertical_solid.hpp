#pragma once
// Solids of revolution about a vertical axis, the building block of safety and wind shapes
// (paper Sec. IV: "a union of simple geometrical shapes such as cylinders and cones").
#include <Eigen/Core>
#include <vector>

namespace windres {

// A frustum between heights z_bottom < z_top (relative to the drone centre, z up), with radius
// r_top at z_top and r_bottom at z_bottom. A cylinder has r_top == r_bottom; a cone has one radius 0.
struct Frustum {
  double z_bottom = 0.0;
  double z_top = 0.0;
  double r_bottom = 0.0;
  double r_top = 0.0;

  double radius_at(double z) const;  // 0 outside [z_bottom, z_top]
  double max_radius() const { return r_bottom > r_top ? r_bottom : r_top; }
  double volume() const;
};

// Union of vertical frusta sharing one axis through the drone centre.
class VerticalSolid {
 public:
  VerticalSolid() = default;
  explicit VerticalSolid(std::vector<Frustum> parts);
  static VerticalSolid cylinder(double radius, double height);  // centred on the drone

  const std::vector<Frustum>& parts() const { return parts_; }
  bool empty() const { return parts_.empty(); }
  double radius_at(double z) const;  // largest radius of any part at height z
  bool contains(const Eigen::Vector3d& local_point) const;
  double z_min() const;
  double z_max() const;
  double max_radius() const;
  double volume() const;  // volume of the union (parts are stacked without overlap when fitted)

  // Uniform scaling about the drone centre. Fitted wind shapes are star-shaped about the centre,
  // so a larger factor gives a superset (needed for conservative footprints).
  VerticalSolid scaled(double factor) const;
  bool is_star_shaped_about_centre() const;

  // Circumscribing vertical cylinders, each at most `slab` tall: a superset of the solid, used for
  // exact cell-overlap tests (a cylinder swept along a segment against a box is exact and cheap).
  std::vector<Frustum> circumscribing_cylinders(double slab) const;

 private:
  std::vector<Frustum> parts_;
};

}  // namespace windres
