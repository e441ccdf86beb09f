#include "windres/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "windres/parallel.hpp"
#include "windres/sim/simulation.hpp"

namespace windres::sim {

void SimConfig::check() const {
  auto positive = [](double v, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("simulation config: ") + what + " must be finite and > 0, got " +
                                  std::to_string(v));
  };
  positive(dt, "dt");
  positive(max_time, "max_time");
  positive(goal_tolerance, "goal_tolerance");
  positive(deadlock_window, "deadlock_window");
  positive(separation_radius, "separation_radius");
  if (!(noise_std >= 0.0) || !std::isfinite(noise_std))
    throw std::invalid_argument("simulation config: noise_std must be finite and >= 0, got " +
                                std::to_string(noise_std));
  if (!(settle_time >= 0.0) || !(record_interval >= 0.0) || !(deadlock_distance >= 0.0))
    throw std::invalid_argument("simulation config: settle_time, record_interval and deadlock_distance must be >= 0");
  positive(rejection_time_constant, "rejection_time_constant");
  if (!(neighbor_skin >= 0.0) || !std::isfinite(neighbor_skin))
    throw std::invalid_argument("simulation config: neighbor_skin must be finite and >= 0, got " +
                                std::to_string(neighbor_skin));
  if (threads < 0)
    throw std::invalid_argument("simulation config: threads must be >= 0 (0: automatic), got " +
                                std::to_string(threads));
  if (!(rejection_reserve_horizontal >= 0.0) || !(rejection_reserve_vertical >= 0.0))
    throw std::invalid_argument("simulation config: rejection reserves must be >= 0");
  gains.check();
  downwash.check();
}

void Scenario::check() const {
  drone.check();
  const size_t n = starts.size();
  if (goals.size() != n)
    throw std::invalid_argument("scenario: " + std::to_string(goals.size()) + " goals for " + std::to_string(n) +
                                " drones");
  if (!scripted.empty() && scripted.size() != n)
    throw std::invalid_argument("scenario: " + std::to_string(scripted.size()) + " scripted entries for " +
                                std::to_string(n) + " drones");
  for (size_t i = 0; i < n; ++i) {
    if (!starts[i].allFinite())
      throw std::invalid_argument("scenario: drone " + std::to_string(i) + " has a non-finite start");
    if (!goals[i].allFinite())
      throw std::invalid_argument("scenario: drone " + std::to_string(i) + " has a non-finite goal");
  }
}

int threads_for(int requested, int drones) {
  if (requested < 0)
    throw std::invalid_argument("simulation config: threads must be >= 0, got " + std::to_string(requested));
  if (requested > 0) return std::max(1, std::min(requested, std::max(1, drones)));
  if (drones < kShareStepsFrom) return 1;
  return std::clamp(hardware_threads(), 1, 8);
}

RunResult simulate(const Scenario& sc, Controller& controller, const SimConfig& cfg) {
  sc.check();
  cfg.check();
  return Simulation(sc, controller, cfg).run();
}

}  // namespace windres::sim
