#pragma once
// DroneProfile: what windres needs to know about one drone type (paper Sec. IV): size, speed and
// acceleration limits, stopping distances, the measured wind field and the buffers derived from them.
#include <Eigen/Core>
#include <string>

#include "windres/geometry/stopping_distance.hpp"
#include "windres/geometry/vertical_solid.hpp"
#include "windres/geometry/wind_readings.hpp"

namespace windres {

struct MotionLimits {
  double v_horizontal = 1.0;  // m/s
  double v_vertical = 0.5;    // m/s
  double a_horizontal = 1.0;  // m/s^2
  double a_vertical = 0.5;    // m/s^2
  void check() const;
};

// Physical rotor data, for downwash models (momentum theory) in the simulator.
struct RotorGeometry {
  double mass = 0.032;          // kg, flying mass
  int rotor_count = 4;
  double rotor_radius = 0.0235;  // m
  double arm_length = 0.046;     // m, centre to rotor axis
  void check() const;
};

class DroneProfile {
 public:
  DroneProfile() = default;
  DroneProfile(std::string name, double body_radius, double body_height, double safety_radius, double safety_height,
               MotionLimits limits, RotorGeometry rotor, StoppingDistanceTable stopping, WindReadings wind_readings,
               double wind_threshold, double wind_growth_per_speed);

  const std::string& name() const { return name_; }
  double body_radius() const { return body_radius_; }
  double body_height() const { return body_height_; }
  double safety_radius() const { return safety_radius_; }
  double safety_height() const { return safety_height_; }
  const MotionLimits& limits() const { return limits_; }
  const RotorGeometry& rotor() const { return rotor_; }
  const StoppingDistanceTable& stopping() const { return stopping_; }
  const WindReadings& wind_readings() const { return wind_readings_; }
  double wind_threshold() const { return wind_threshold_; }
  double wind_growth_per_speed() const { return wind_growth_per_speed_; }

  const VerticalSolid& safety_shape() const { return safety_shape_; }
  const VerticalSolid& hover_wind_shape() const { return wind_shape_; }
  // Wind shape grows with speed: scale factor 1 + growth * speed about the drone centre.
  double wind_scale(double speed) const { return 1.0 + wind_growth_per_speed_ * speed; }
  VerticalSolid wind_shape(double speed) const { return wind_shape_.scaled(wind_scale(speed)); }
  // Stopping distance for velocity v (m/s, world frame).
  double stopping_distance(const Eigen::Vector3d& velocity) const;
  double stopping_distance(double speed, double elevation) const { return stopping_(speed, elevation); }

 private:
  std::string name_;
  double body_radius_ = 0.0, body_height_ = 0.0, safety_radius_ = 0.0, safety_height_ = 0.0;
  MotionLimits limits_;
  RotorGeometry rotor_;
  StoppingDistanceTable stopping_;
  WindReadings wind_readings_;
  double wind_threshold_ = 0.0;
  double wind_growth_per_speed_ = 0.0;
  VerticalSolid safety_shape_;
  VerticalSolid wind_shape_;
};

}  // namespace windres
