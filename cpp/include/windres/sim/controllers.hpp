#pragma once
// Factory for the reactive baselines of Sec. VIII (IM, BVC, APF), by name, with numeric options.
#include <map>
#include <memory>
#include <string>

#include "windres/sim/drone_params.hpp"
#include "windres/sim/world_state.hpp"

namespace windres::sim {

// name: "im", "bvc" or "apf"; options: see each controller's Options (unknown keys throw).
std::unique_ptr<Controller> make_reactive_controller(const std::string& name, const DroneParams& drone,
                                                     const std::map<std::string, double>& options);

}  // namespace windres::sim
