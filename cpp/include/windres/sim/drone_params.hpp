#pragma once
// The physical data of one simulated drone (Sec. VIII, Experiment 1: "a simple drone dynamics model
// in which the drone can move freely in any direction subject to some speed and acceleration
// constraints"), extracted once from a DroneProfile so that the inner simulation loop touches only
// plain numbers.
#include <Eigen/Core>

#include "windres/geometry/drone_profile.hpp"
#include "windres/geometry/vertical_solid.hpp"

namespace windres::sim {

struct DroneParams {
  MotionLimits limits;          // speed and acceleration limits of the point mass
  double mass = 0.032;          // kg
  int rotor_count = 4;
  double rotor_radius = 0.0235;  // m
  double arm_length = 0.046;     // m
  double body_radius = 0.05;     // m, body cylinder (collisions)
  double body_height = 0.03;     // m
  double safety_radius = 0.08;   // m, safety cylinder (IM look-ahead)
  double safety_height = 0.1;    // m
  // Wind buffer of the profile (for the "time in another drone's wind buffer" metric); empty
  // when the drone was not made from a profile. The shape scales by 1 + growth * speed.
  VerticalSolid wind_shape;
  double wind_growth_per_speed = 0.0;
  // Stopping distance table of the profile (IM look-ahead); empty table -> v^2 / (2 a).
  StoppingDistanceTable stopping;
  bool has_stopping_table = false;

  void check() const;  // throws std::invalid_argument naming the bad value
  // Stopping distance at velocity v: the profile's table if present, else kinematic v^2/(2a).
  double stopping_distance(const Eigen::Vector3d& velocity) const;
  // True if a point (relative to the drone centre) lies in the wind buffer at the given speed.
  bool in_wind_buffer(const Eigen::Vector3d& local_point, double speed) const;
};

DroneParams params_from_profile(const DroneProfile& profile);

}  // namespace windres::sim
