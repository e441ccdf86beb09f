#pragma once
// A detour: rest-to-rest straight segments through waypoints, with an optional hold (hover) at
// each inner waypoint. Segments are the same trapezoidal flights as the planner's straight lines,
// so every limit holds on each of them and the drone is at rest at every waypoint.
#include <Eigen/Core>
#include <vector>

#include "windres/motion/polynomial_trajectory.hpp"
#include "windres/motion/straight_line_motion.hpp"

namespace windres {

class WaypointPath {
 public:
  // waypoints: start, inner waypoints..., goal (at least 2). holds: empty, or one per waypoint
  // (seconds of hover there; the first and last are ignored: the schedule decides those).
  WaypointPath(const std::vector<Eigen::Vector3d>& waypoints, const MotionLimits& limits,
               const std::vector<double>& holds = {});

  // The path through `waypoints` holding at each inner waypoint just long enough that every
  // segment leaves at a multiple of `step` (so its footprint is a straight line's, shifted).
  static WaypointPath step_aligned(const std::vector<Eigen::Vector3d>& waypoints, const MotionLimits& limits,
                                   double step);
  // Does every segment leave at a multiple of `step`?
  bool aligned_to(double step) const;
  // When segment k leaves (local flight time, after the hold before it).
  double segment_start(std::size_t k) const;

  const std::vector<StraightLineMotion>& segments() const { return segments_; }
  const std::vector<Eigen::Vector3d>& waypoints() const { return waypoints_; }
  const std::vector<double>& holds() const { return holds_; }
  double duration() const { return duration_; }
  Eigen::Vector3d position(double t) const;  // t in local flight time, clamped
  // Positions every dt from 0 until the drone has arrived (the last sample is the goal).
  std::vector<Eigen::Vector3d> samples(double dt) const;
  // Exact polynomial pieces: three per segment and one constant piece per hold.
  PolynomialTrajectory to_polynomial() const;

 private:
  std::vector<Eigen::Vector3d> waypoints_;
  std::vector<double> holds_;
  std::vector<StraightLineMotion> segments_;
  double duration_ = 0.0;
};

}  // namespace windres
