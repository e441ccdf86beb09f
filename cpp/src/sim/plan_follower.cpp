#include "windres/sim/plan_follower.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace windres::sim {

PlanFollower::PlanFollower(std::vector<Eigen::Vector3d> starts, std::vector<double> start_times,
                           std::vector<PolynomialTrajectory> trajectories)
    : starts_(std::move(starts)), start_times_(std::move(start_times)), trajectories_(std::move(trajectories)) {
  if (start_times_.size() != starts_.size() || trajectories_.size() != starts_.size())
    throw std::invalid_argument("plan follower: " + std::to_string(starts_.size()) + " starts, " +
                                std::to_string(start_times_.size()) + " start times, " +
                                std::to_string(trajectories_.size()) + " trajectories");
  for (size_t i = 0; i < starts_.size(); ++i) {
    if (!(start_times_[i] >= 0.0) || !std::isfinite(start_times_[i]))
      throw std::invalid_argument("plan follower: drone " + std::to_string(i) + " has start time " +
                                  std::to_string(start_times_[i]));
    end_time_ = std::max(end_time_, start_times_[i] + trajectories_[i].duration());
  }
}

void PlanFollower::command(const WorldState& world, std::vector<Command>& out) {
  if (static_cast<int>(starts_.size()) != world.size())
    throw std::invalid_argument("plan follower: plan has " + std::to_string(starts_.size()) + " drones, world " +
                                std::to_string(world.size()));
  for (size_t i = 0; i < out.size(); ++i) command_one(world.t, static_cast<int>(i), out[i]);
}

void PlanFollower::command_range(double t, int begin, int end, std::vector<Command>& out) const {
  for (int i = begin; i < end; ++i) command_one(t, i, out[i]);
}

void PlanFollower::command_one(double t, int i, Command& c) const {
  c.track_position = true;
  const double local = t - start_times_[i];
  const auto& traj = trajectories_[i];
  if (local < 0.0) {
    c.position = starts_[i];
    c.velocity.setZero();
    c.acceleration.setZero();
  } else if (local >= traj.duration()) {
    c.position = traj.pieces().empty() ? starts_[i] : traj.position(traj.duration());
    c.velocity.setZero();
    c.acceleration.setZero();
  } else {
    c.position = traj.position(local);
    c.velocity = traj.velocity(local);
    c.acceleration = traj.acceleration(local);
  }
}

}  // namespace windres::sim
