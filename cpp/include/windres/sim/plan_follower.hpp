#pragma once
// Plan follower (Sec. III / VIII): executes a timed formation plan. Drone i hovers at its start
// until its start time t_i, then tracks its polynomial trajectory (position, velocity and
// acceleration feed-forward), then holds its goal.
#include <vector>

#include "windres/motion/polynomial_trajectory.hpp"
#include "windres/sim/world_state.hpp"

namespace windres::sim {

class PlanFollower final : public Controller {
 public:
  PlanFollower(std::vector<Eigen::Vector3d> starts, std::vector<double> start_times,
               std::vector<PolynomialTrajectory> trajectories);
  std::string name() const override { return "plan"; }
  void command(const WorldState& world, std::vector<Command>& out) override;
  bool independent() const override { return true; }
  void command_one(double t, int drone, Command& out) const override;
  void command_range(double t, int begin, int end, std::vector<Command>& out) const override;
  bool done(double t) const override { return t >= end_time_; }
  double plan_makespan() const { return end_time_; }

 private:
  std::vector<Eigen::Vector3d> starts_;
  std::vector<double> start_times_;
  std::vector<PolynomialTrajectory> trajectories_;
  double end_time_ = 0.0;
};

}  // namespace windres::sim
