#include "windres/sim/reference_follower.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace windres::sim {

ReferenceFollower::ReferenceFollower(std::vector<SampledTrajectory> references) : refs_(std::move(references)) {
  for (size_t i = 0; i < refs_.size(); ++i) {
    if (refs_[i].empty())
      throw std::invalid_argument("reference follower: drone " + std::to_string(i) + " has no reference");
    end_time_ = std::max(end_time_, refs_[i].end_time());
  }
}

void ReferenceFollower::command(const WorldState& world, std::vector<Command>& out) {
  if (static_cast<int>(refs_.size()) != world.size())
    throw std::invalid_argument("reference follower: " + std::to_string(refs_.size()) + " references for " +
                                std::to_string(world.size()) + " drones");
  for (size_t i = 0; i < out.size(); ++i) command_one(world.t, static_cast<int>(i), out[i]);
}

}  // namespace windres::sim
