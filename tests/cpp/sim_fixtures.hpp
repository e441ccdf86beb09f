#pragma once
// Shared fixtures for the simulator's C++ tests: a Crazyflie-like point mass, random straight
// flights sampled at 100 Hz, and the check that two runs are the same to the bit.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "windres/sim/drone_params.hpp"
#include "windres/sim/run_result.hpp"
#include "windres/sim/simulator.hpp"
#include "windres/sim/sampled_trajectory.hpp"

namespace windres::sim::fixtures {

inline DroneParams crazyflie() {
  DroneParams d;  // defaults are the Crazyflie 2.1 rotor data
  d.limits = MotionLimits{1.0, 0.5, 1.0, 0.5};
  d.body_radius = 0.065;
  d.body_height = 0.03;
  d.safety_radius = 0.1;
  d.safety_height = 0.12;
  return d;
}

// A scene of one drone type flying from starts to goals.
inline Scenario scene(const DroneParams& drone, const std::vector<Eigen::Vector3d>& starts,
                      const std::vector<Eigen::Vector3d>& goals) {
  Scenario sc;
  sc.drone = drone;
  sc.starts = starts;
  sc.goals = goals;
  return sc;
}

// A configuration that flies exactly `seconds` (no early stop at the goals).
inline SimConfig fixed_length(double seconds) {
  SimConfig cfg;
  cfg.max_time = seconds;
  cfg.stop_when_done = false;
  return cfg;
}

// n start and goal points uniformly in [0, side]^2 x [z0, z0 + height] (a, then b, per drone).
inline void random_endpoints(int n, unsigned seed, double side, double z0, double height,
                             std::vector<Eigen::Vector3d>& a, std::vector<Eigen::Vector3d>& b) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, side);
  a.resize(n);
  b.resize(n);
  for (int i = 0; i < n; ++i) {
    a[i] = Eigen::Vector3d(U(rng), U(rng), z0 + U(rng) / side * height);
    b[i] = Eigen::Vector3d(U(rng), U(rng), z0 + U(rng) / side * height);
  }
}

// Drone i flies from a[i] to b[i] at constant speed in (samples - 1) steps of 10 ms.
inline std::vector<SampledTrajectory> straight_lines(const std::vector<Eigen::Vector3d>& a,
                                                     const std::vector<Eigen::Vector3d>& b, int samples = 301) {
  std::vector<SampledTrajectory> refs;
  for (size_t i = 0; i < a.size(); ++i) {
    std::vector<Eigen::Vector3d> s(samples);
    for (int k = 0; k < samples; ++k) s[k] = a[i] + (b[i] - a[i]) * (k / static_cast<double>(samples - 1));
    refs.emplace_back(0.0, 0.01, s);
  }
  return refs;
}

// Trajectories, collisions, minimum separation, wind time and step count all equal.
inline void expect_same_run(const RunResult& a, const RunResult& b, const std::string& what) {
  ASSERT_EQ(a.positions.size(), b.positions.size()) << what;
  for (size_t k = 0; k < a.positions.size(); ++k) ASSERT_EQ(a.positions[k], b.positions[k]) << what << " at " << k;
  for (size_t k = 0; k < a.velocities.size(); ++k) ASSERT_EQ(a.velocities[k], b.velocities[k]) << what << " at " << k;
  ASSERT_EQ(a.collisions.size(), b.collisions.size()) << what;
  for (size_t k = 0; k < a.collisions.size(); ++k) {
    EXPECT_EQ(a.collisions[k].i, b.collisions[k].i) << what;
    EXPECT_EQ(a.collisions[k].j, b.collisions[k].j) << what;
    EXPECT_EQ(a.collisions[k].t_begin, b.collisions[k].t_begin) << what;
    EXPECT_EQ(a.collisions[k].t_end, b.collisions[k].t_end) << what;
    EXPECT_EQ(a.collisions[k].min_distance, b.collisions[k].min_distance) << what;
  }
  EXPECT_EQ(a.min_separation, b.min_separation) << what;
  EXPECT_EQ(a.min_separation_i, b.min_separation_i) << what;
  EXPECT_EQ(a.min_separation_j, b.min_separation_j) << what;
  EXPECT_EQ(a.min_separation_time, b.min_separation_time) << what;
  EXPECT_EQ(a.wind_time, b.wind_time) << what;
  EXPECT_EQ(a.steps, b.steps) << what;
}

}  // namespace windres::sim::fixtures
