#pragma once
// Artificial potential field baseline (Sec. VIII, after Khatib 1986 / Sun et al. 2017): each drone
// descends the potential U = U_goal - sum_j w U_j, i.e. its commanded velocity is the attraction
// k_att (g - p) (saturated at the speed limit) plus repulsion from every drone closer than the
// influence distance d0: k_rep (1/d - 1/d0) / d^2 along the away direction, with d measured in
// coordinates stretched vertically by 1/vertical_scale (downwash: keep farther apart vertically).
#include <Eigen/Core>

#include "windres/sim/drone_params.hpp"
#include "windres/sim/world_state.hpp"

namespace windres::sim {

class PotentialField : public Controller {
 public:
  struct Options {
    double k_attract = 1.0;        // 1/s
    double k_repulse = 0.3;        // m^3/s (weight of the other drones' potentials)
    double influence = 1.0;        // d0 (m, stretched)
    double vertical_scale = 2.0;   // vertical distances count 1/scale
    double arrive_radius = 0.05;   // m: position hold on the goal inside this distance
    double max_speed = 0.0;        // m/s cap on the commanded speed (0: the profile's limits)
  };
  PotentialField(const DroneParams& drone, Options options);
  std::string name() const override { return "apf"; }
  bool reactive() const override { return true; }
  void command(const WorldState& world, std::vector<Command>& out) override;

 private:
  DroneParams drone_;
  Options opt_;
};

}  // namespace windres::sim
