#include "windres/geometry/drone_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace windres {

namespace {
void require_positive(double v, const std::string& what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument("profile: " + what + " must be positive and finite, got " + std::to_string(v));
}
}  // namespace

void MotionLimits::check() const {
  require_positive(v_horizontal, "v_horizontal");
  require_positive(v_vertical, "v_vertical");
  require_positive(a_horizontal, "a_horizontal");
  require_positive(a_vertical, "a_vertical");
}

void RotorGeometry::check() const {
  require_positive(mass, "mass");
  require_positive(rotor_radius, "rotor_radius");
  if (rotor_count < 1)
    throw std::invalid_argument("profile: rotor_count must be >= 1, got " + std::to_string(rotor_count));
  if (!(arm_length >= 0.0)) throw std::invalid_argument("profile: arm_length must be >= 0");
}

DroneProfile::DroneProfile(std::string name, double body_radius, double body_height, double safety_radius,
                           double safety_height, MotionLimits limits, RotorGeometry rotor,
                           StoppingDistanceTable stopping, WindReadings wind_readings, double wind_threshold,
                           double wind_growth_per_speed)
    : name_(std::move(name)),
      body_radius_(body_radius),
      body_height_(body_height),
      safety_radius_(safety_radius),
      safety_height_(safety_height),
      limits_(limits),
      rotor_(rotor),
      stopping_(std::move(stopping)),
      wind_readings_(std::move(wind_readings)),
      wind_threshold_(wind_threshold),
      wind_growth_per_speed_(wind_growth_per_speed) {
  require_positive(body_radius_, "body_radius");
  require_positive(body_height_, "body_height");
  require_positive(safety_radius_, "safety_radius");
  require_positive(safety_height_, "safety_height");
  if (safety_radius_ < body_radius_ || safety_height_ < body_height_)
    throw std::invalid_argument(
        "profile: the safety cylinder must contain the body (safety_radius >= body_radius, safety_height >= "
        "body_height)");
  limits_.check();
  rotor_.check();
  if (!(wind_growth_per_speed_ >= 0.0) || !std::isfinite(wind_growth_per_speed_))
    throw std::invalid_argument("profile: wind_growth_per_speed must be >= 0, got " +
                                std::to_string(wind_growth_per_speed_));
  safety_shape_ = VerticalSolid::cylinder(safety_radius_, safety_height_);
  wind_shape_ = fit_wind_shape(wind_readings_, wind_threshold_);
}

double DroneProfile::stopping_distance(const Eigen::Vector3d& v) const {
  const double speed = v.norm();
  if (speed <= 0.0) return 0.0;
  const double elevation = std::asin(std::clamp(v.z() / speed, -1.0, 1.0));
  return stopping_(speed, elevation);
}

}  // namespace windres
