#pragma once
// Shared fixtures for the C++ tests: a Crazyflie-like profile with a synthetic wind field, and
// random straight-line flights in a small arena.
#include <cmath>
#include <random>

#include "windres/geometry/drone_profile.hpp"

namespace windres::fixtures {

inline WindReadings synthetic_readings() {
  WindReadings w;
  for (double h = -1.2; h <= 0.1001; h += 0.05) w.heights.push_back(h);
  for (double r = 0.0; r <= 0.4001; r += 0.025) w.radii.push_back(r);
  for (double h : w.heights) {
    std::vector<double> row;
    for (double r : w.radii) {
      const double depth = -h;
      const double uc = depth >= 0 ? 4.3 * 0.55 / (0.55 + depth) : 2.0 * std::exp(-(depth / 0.03) * (depth / 0.03));
      const double half = 0.07 + 0.1 * std::max(depth, 0.0);
      row.push_back(uc * std::exp(-std::log(2.0) * (r / half) * (r / half)));
    }
    w.speeds.push_back(row);
  }
  return w;
}

inline StoppingDistanceTable synthetic_stopping() {
  std::vector<double> speeds{0.0, 0.5, 1.0, 1.5, 2.0};
  std::vector<double> elevations{-1.5707963267948966, 0.0, 1.5707963267948966};
  std::vector<std::vector<double>> d;
  for (double v : speeds) d.push_back({v * 0.1 + v * v / 2.0, v * 0.1 + v * v / 4.0, v * 0.1 + v * v / 6.0});
  return StoppingDistanceTable(speeds, elevations, d);
}

inline DroneProfile test_profile(double wind_threshold = 1.5) {
  return DroneProfile("test", 0.065, 0.03, 0.1, 0.12, MotionLimits{1.0, 0.5, 1.0, 0.5}, RotorGeometry{},
                      synthetic_stopping(), synthetic_readings(), wind_threshold, 0.3);
}

inline Eigen::Vector3d random_point(std::mt19937_64& rng, double x = 5.0, double y = 5.0, double z_lo = 0.5,
                                    double z_hi = 3.0) {
  std::uniform_real_distribution<double> ux(0.0, x), uy(0.0, y), uz(z_lo, z_hi);
  return Eigen::Vector3d(ux(rng), uy(rng), uz(rng));
}

}  // namespace windres::fixtures
