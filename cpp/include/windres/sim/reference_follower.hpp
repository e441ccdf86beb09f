#pragma once
// Controller that makes every drone track its own sampled reference trajectory (position,
// finite-difference velocity and acceleration as feed-forward). Used for replays and for the
// deviation predictor's training data (issue 4: fly_references).
#include <vector>

#include "windres/sim/sampled_trajectory.hpp"
#include "windres/sim/world_state.hpp"

namespace windres::sim {

class ReferenceFollower final : public Controller {
 public:
  explicit ReferenceFollower(std::vector<SampledTrajectory> references);
  std::string name() const override { return "reference"; }
  void command(const WorldState& world, std::vector<Command>& out) override;
  bool independent() const override { return true; }
  void command_one(double t, int drone, Command& out) const override {
    refs_[drone].sample(t, out.position, out.velocity, out.acceleration);
    out.track_position = true;
  }
  void command_range(double t, int begin, int end, std::vector<Command>& out) const override {  // command_one inlined
    for (int i = begin; i < end; ++i) command_one(t, i, out[i]);
  }
  bool done(double t) const override { return t >= end_time_; }

 private:
  std::vector<SampledTrajectory> refs_;
  double end_time_ = 0.0;
};

}  // namespace windres::sim
