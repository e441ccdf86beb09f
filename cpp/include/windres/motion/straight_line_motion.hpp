#pragma once
// Straight-line, rest-to-rest motion plan from a start to a goal within a profile's horizontal and
// vertical limits (paper Sec. III, the motion plans whose start times the planner adjusts).
#include <Eigen/Core>

#include "windres/geometry/drone_profile.hpp"
#include "windres/motion/polynomial_trajectory.hpp"
#include "windres/motion/trapezoidal_profile.hpp"

namespace windres {

class StraightLineMotion {
 public:
  StraightLineMotion() = default;
  StraightLineMotion(const Eigen::Vector3d& start, const Eigen::Vector3d& goal, const MotionLimits& limits);

  const Eigen::Vector3d& start() const { return start_; }
  const Eigen::Vector3d& goal() const { return goal_; }
  const Eigen::Vector3d& direction() const { return direction_; }  // unit (zero if start == goal)
  double length() const { return profile_.length(); }
  double duration() const { return profile_.duration(); }  // |Traj|
  const TrapezoidalProfile& profile() const { return profile_; }

  Eigen::Vector3d position(double t) const;  // t in local flight time, clamped
  Eigen::Vector3d velocity(double t) const;
  double along(double t) const { return profile_.at(t).s; }  // distance from start along the line

  // The same motion as exact polynomial pieces (one per phase: accelerate, cruise, decelerate).
  PolynomialTrajectory to_polynomial() const;

  // Speed and acceleration caps along a direction given axis-wise limits: the largest values whose
  // horizontal and vertical components both stay within the limits.
  static double line_limit(const Eigen::Vector3d& unit_direction, double horizontal, double vertical);

 private:
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_ = Eigen::Vector3d::Zero();
  TrapezoidalProfile profile_;
};

}  // namespace windres
