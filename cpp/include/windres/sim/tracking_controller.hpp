#pragma once
// Tracking controller of the point-mass drone: PD feedback on position and velocity error plus
// the reference's acceleration as feed-forward (the structure of the Crazyflie's position
// controllers, e.g. Mellinger & Kumar 2011), saturated so that the drone's own acceleration and
// speed never exceed the profile's limits (horizontal norm and vertical magnitude separately).
#include <Eigen/Core>
#include <cmath>

#include "windres/sim/drone_params.hpp"
#include "windres/sim/world_state.hpp"

namespace windres::sim {

struct TrackingGains {
  // Calibrated on the Neural-Swarm flights (docs/simulator.md): natural frequency and damping of
  // the closed loop, kp = w^2, kd = 2 zeta w.
  double kp_horizontal = 16.0;
  double kd_horizontal = 8.0;
  double kp_vertical = 16.0;
  double kd_vertical = 8.0;
  void check() const;
  static TrackingGains from_frequency(double omega_h, double zeta_h, double omega_v, double zeta_v);
};

// Clamp a vector to a horizontal-norm limit and a vertical-magnitude limit.
inline Eigen::Vector3d clamp_split(const Eigen::Vector3d& x, double horizontal, double vertical) {
  Eigen::Vector3d y = x;
  const double h2 = x.x() * x.x() + x.y() * x.y();
  if (h2 > horizontal * horizontal) {
    const double s = horizontal / std::sqrt(h2);
    y.x() *= s;
    y.y() *= s;
  }
  if (y.z() > vertical) y.z() = vertical;
  if (y.z() < -vertical) y.z() = -vertical;
  return y;
}

// Commanded acceleration for one step of length dt from state (p, v); within the limits, and such
// that v + a dt is within the speed limits whenever v is.
inline Eigen::Vector3d tracking_acceleration(const Command& cmd, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                                             const MotionLimits& limits, const TrackingGains& gains, double dt) {
  Eigen::Vector3d a = cmd.acceleration;
  const Eigen::Vector3d ev = cmd.velocity - v;
  a.x() += gains.kd_horizontal * ev.x();
  a.y() += gains.kd_horizontal * ev.y();
  a.z() += gains.kd_vertical * ev.z();
  if (cmd.track_position) {
    const Eigen::Vector3d ep = cmd.position - p;
    a.x() += gains.kp_horizontal * ep.x();
    a.y() += gains.kp_horizontal * ep.y();
    a.z() += gains.kp_vertical * ep.z();
  }
  // Speed limit: aim at a next velocity within the limits, then the acceleration limit. Both sets
  // are convex and the horizontal and vertical parts are scaled separately, so each stays a convex
  // combination of the current and the aimed velocity: v + a dt is within the limits when v is.
  const Eigen::Vector3d v_next = clamp_split(v + a * dt, limits.v_horizontal, limits.v_vertical);
  return clamp_split((v_next - v) / dt, limits.a_horizontal, limits.a_vertical);
}

}  // namespace windres::sim
