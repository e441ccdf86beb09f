#pragma once
// Intersection management baseline (Sec. VIII, after Wang & Rubenstein 2020, "Walk, Stop, Count,
// and Swap"): every drone flies straight to its goal at the profile's line speed and brakes to a
// stop when a collision is imminent: another drone's safety cylinder lies within its look-ahead,
// the swept safety cylinder from its position along the flight direction over the stopping
// distance at cruise speed (plus one safety radius). It resumes when the way is clear.
#include <Eigen/Core>

#include "windres/sim/drone_params.hpp"
#include "windres/sim/world_state.hpp"

namespace windres::sim {

class IntersectionManager : public Controller {
 public:
  struct Options {
    double speed_scale = 1.0;      // cruise speed = scale * line speed limit
    double lookahead_scale = 1.0;  // look-ahead = scale * (stopping distance + safety radius)
    double arrive_radius = 0.1;    // m: position hold on the goal inside this distance
  };
  IntersectionManager(const DroneParams& drone, Options options);
  std::string name() const override { return "im"; }
  bool reactive() const override { return true; }
  void command(const WorldState& world, std::vector<Command>& out) override;
  // True if the safety cylinder swept from p along unit dir over [0, length] overlaps a safety
  // cylinder at q that lies ahead (exact interval test).
  bool blocks(const Eigen::Vector3d& p, const Eigen::Vector3d& dir, double length, const Eigen::Vector3d& q) const;
  const std::vector<char>& stopped() const { return stopped_; }

 private:
  DroneParams drone_;
  Options opt_;
  std::vector<char> stopped_;
};

}  // namespace windres::sim
