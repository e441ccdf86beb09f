#pragma once
// Clearance against drones that hover where they are: the checks of the sequential detour
// construction (sequential_legs.hpp). They use the exact pair check of the delay refinement, over
// intervals that are whole multiples of its own, so a flight found clear here is clear there too (a
// longer interval's swept buffers contain those of the shorter intervals inside it).
#include <Eigen/Core>
#include <vector>

#include "windres/schedule/exact_compatibility.hpp"

namespace windres {

// A drone hovering at a point, seen by the drone being moved under the pair's mode.
struct Hover {
  Eigen::Vector3d at;
  Compatibility mode;
};

class StaticClearance {
 public:
  StaticClearance(const DroneProfile& profile, double interval, double step);

  const DroneProfile& profile() const { return profile_; }
  // Does a drone hovering at p clash with one hovering at q?
  bool hover_clash(const Eigen::Vector3d& p, const Eigen::Vector3d& q, Compatibility mode) const;
  // Does the rest-to-rest flight a -> b clash with a drone hovering at q?
  bool flight_clash(const StraightLineMotion& flight, const Eigen::Vector3d& q, Compatibility mode) const;
  // Is the flight a -> b clear of every hover (its own endpoints included)?
  bool flight_clear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::vector<Hover>& hovers) const;
  bool pose_clear(const Eigen::Vector3d& p, const std::vector<Hover>& hovers) const;
  // How far from a flight's line a hovering drone can matter, horizontally and vertically.
  double reach_xy() const { return reach_xy_; }
  double reach_z() const { return reach_z_; }
  // The same for two hovering drones.
  double hover_reach_xy() const { return hover_reach_xy_; }
  double hover_reach_z() const { return hover_reach_z_; }

 private:
  bool near(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& q) const;
  bool clear(const StraightLineMotion& flight, const std::vector<Hover>& hovers) const;
  const DroneProfile& profile_;
  ExactPairCheck check_;
  double reach_xy_ = 0.0, reach_z_ = 0.0, hover_reach_xy_ = 0.0, hover_reach_z_ = 0.0;
};

}  // namespace windres
