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
  // Can a drone arrive at p (leave p) while another hovers at q: is some slow, short final (first)
  // flight into (out of) p, from one of 26 directions, clear of q? Any motion grows the buffers, so
  // two poses can be clear at rest and still leave no arrival (departure) beside each other.
  bool arrival_clear(const Eigen::Vector3d& p, const Eigen::Vector3d& q, Compatibility mode) const;
  bool departure_clear(const Eigen::Vector3d& p, const Eigen::Vector3d& q, Compatibility mode) const;
  // The length of those flights: the path search's lattice spacing, the shortest flight it makes.
  static constexpr double kApproach = 0.1;
  // How far from a flight's line a hovering drone can matter, horizontally and vertically.
  double reach_xy() const { return reach_xy_; }
  double reach_z() const { return reach_z_; }
  // The same for two hovering drones.
  double hover_reach_xy() const { return hover_reach_xy_; }
  double hover_reach_z() const { return hover_reach_z_; }
  // The same for a drone on one of the approach flights and one hovering.
  double approach_reach_xy() const { return approach_reach_xy_; }
  double approach_reach_z() const { return approach_reach_z_; }

 private:
  bool near(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& q) const;
  bool clear(const StraightLineMotion& flight, const std::vector<Hover>& hovers) const;
  bool approach_clear(const Eigen::Vector3d& p, const Eigen::Vector3d& q, Compatibility mode, bool arriving) const;
  const DroneProfile& profile_;
  ExactPairCheck check_;
  static std::vector<Eigen::Vector3d> approach_directions();
  // How far from a flight at speeds up to v a hovering drone can matter (horizontally, vertically).
  std::pair<double, double> reach_at(double v) const;
  double reach_xy_ = 0.0, reach_z_ = 0.0, hover_reach_xy_ = 0.0, hover_reach_z_ = 0.0;
  double approach_reach_xy_ = 0.0, approach_reach_z_ = 0.0;
};

}  // namespace windres
