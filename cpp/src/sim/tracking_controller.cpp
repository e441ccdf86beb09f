#include "windres/sim/tracking_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace windres::sim {

void TrackingGains::check() const {
  for (double g : {kp_horizontal, kd_horizontal, kp_vertical, kd_vertical})
    if (!(g >= 0.0) || !std::isfinite(g))
      throw std::invalid_argument("tracking gains must be finite and >= 0, got " + std::to_string(g));
}

TrackingGains TrackingGains::from_frequency(double omega_h, double zeta_h, double omega_v, double zeta_v) {
  TrackingGains g;
  g.kp_horizontal = omega_h * omega_h;
  g.kd_horizontal = 2.0 * zeta_h * omega_h;
  g.kp_vertical = omega_v * omega_v;
  g.kd_vertical = 2.0 * zeta_v * omega_v;
  g.check();
  return g;
}

Eigen::Vector3d tracking_acceleration(const Command& cmd, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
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
  // are convex, so the final velocity v + a dt stays within the speed limits when v is.
  const Eigen::Vector3d v_next = clamp_split(v + a * dt, limits.v_horizontal, limits.v_vertical);
  a = (v_next - v) / dt;
  // Horizontal and vertical parts are scaled separately: each stays a convex combination of the
  // current and the aimed velocity, hence within its limit.
  return clamp_split(a, limits.a_horizontal, limits.a_vertical);
}

}  // namespace windres::sim
