#pragma once
// A flight from a to b around drones hovering where they are: the straight line if it is clear,
// else the quickest clear path of a few standard detours (a sideways or vertical waypoint, a lane
// beside the line, an altitude layer), else a shortest path on a lattice (A*) shortened to a few
// waypoints. Every segment is a rest-to-rest straight flight checked by StaticClearance.
#include <optional>
#include <vector>

#include "windres/schedule/static_clearance.hpp"

namespace windres {

struct PathSearchOptions {
  double lattice = 0.1;           // A* lattice spacing (m); grown for large rooms
  long max_lattice_nodes = 3000000;
  int max_segments = 9;           // keeps a drone within the Crazyflie's 31 trajectory pieces
  bool lattice_search = true;     // off: the straight line and the standard detours only
};

// Waypoints a, ..., b, or nothing when no clear path was found inside `room`.
std::optional<std::vector<Eigen::Vector3d>> find_path(const StaticClearance& clearance, const Eigen::Vector3d& a,
                                                      const Eigen::Vector3d& b, const std::vector<Hover>& hovers,
                                                      const Box& room, const PathSearchOptions& options);

// The standard detours from a to b (waypoints a, ..., b), quickest first.
std::vector<std::vector<Eigen::Vector3d>> standard_detours(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                           const MotionLimits& limits);

// Duration of rest-to-rest flights through the waypoints.
double path_duration(const std::vector<Eigen::Vector3d>& waypoints, const MotionLimits& limits);

}  // namespace windres
