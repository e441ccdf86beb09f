#include "windres/sim/drone_params.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace windres::sim {

void DroneParams::check() const {
  auto positive = [](double v, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("sim drone parameters: ") + what + " must be finite and > 0, got " +
                                  std::to_string(v));
  };
  positive(limits.v_horizontal, "v_horizontal");
  positive(limits.v_vertical, "v_vertical");
  positive(limits.a_horizontal, "a_horizontal");
  positive(limits.a_vertical, "a_vertical");
  positive(mass, "mass");
  positive(rotor_radius, "rotor_radius");
  positive(body_radius, "body_radius");
  positive(body_height, "body_height");
  if (rotor_count < 1)
    throw std::invalid_argument("sim drone parameters: rotor_count must be >= 1, got " + std::to_string(rotor_count));
  if (!(arm_length >= 0.0))
    throw std::invalid_argument("sim drone parameters: arm_length must be >= 0, got " + std::to_string(arm_length));
}

double DroneParams::stopping_distance(const Eigen::Vector3d& velocity) const {
  const double speed = velocity.norm();
  if (speed <= 0.0) return 0.0;
  if (has_stopping_table) {
    const double elevation = std::asin(std::clamp(velocity.z() / speed, -1.0, 1.0));
    return stopping(speed, elevation);
  }
  const double h = std::hypot(velocity.x(), velocity.y()), v = std::abs(velocity.z());
  // Braking along the line with the largest deceleration whose components fit the limits.
  double a = std::numeric_limits<double>::infinity();
  if (h > 0.0) a = std::min(a, limits.a_horizontal * speed / h);
  if (v > 0.0) a = std::min(a, limits.a_vertical * speed / v);
  return speed * speed / (2.0 * a);
}

bool DroneParams::in_wind_buffer(const Eigen::Vector3d& local_point, double speed) const {
  if (wind_shape.empty()) return false;
  const double scale = 1.0 + wind_growth_per_speed * speed;
  return wind_shape.contains(local_point / scale);
}

DroneParams params_from_profile(const DroneProfile& profile) {
  DroneParams p;
  p.limits = profile.limits();
  p.mass = profile.rotor().mass;
  p.rotor_count = profile.rotor().rotor_count;
  p.rotor_radius = profile.rotor().rotor_radius;
  p.arm_length = profile.rotor().arm_length;
  p.body_radius = profile.body_radius();
  p.body_height = profile.body_height();
  p.safety_radius = profile.safety_radius();
  p.safety_height = profile.safety_height();
  p.wind_shape = profile.hover_wind_shape();
  p.wind_growth_per_speed = profile.wind_growth_per_speed();
  p.stopping = profile.stopping();
  p.has_stopping_table = !profile.stopping().speeds().empty();
  p.check();
  return p;
}

}  // namespace windres::sim
