#pragma once
// The swarm simulator of Sec. VIII, Experiment 1: n point-mass drones with the profile's speed and
// acceleration limits, each either controlled (a Controller gives tracking commands) or scripted
// (replays a sampled trajectory), pushed by the downwash of all others (DownwashModel), stepped
// with a fixed step (semi-implicit Euler). Neighbours for the wind and the metrics come from a
// column grid (or all pairs, the reference the benchmark compares against).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "windres/sim/downwash_model.hpp"
#include "windres/sim/drone_params.hpp"
#include "windres/sim/run_result.hpp"
#include "windres/sim/sampled_trajectory.hpp"
#include "windres/sim/tracking_controller.hpp"
#include "windres/sim/world_state.hpp"

namespace windres::sim {

enum class NeighborMode { Auto, Grid, AllPairs };

struct SimConfig {
  double dt = 0.01;              // s, fixed step
  double max_time = 120.0;       // s, time-out
  bool wind = true;
  double noise_std = 0.0;        // m/s^2, white acceleration noise per axis (process noise)
  std::uint64_t seed = 0;
  double goal_tolerance = 0.1;   // m, "within a tolerance of its goal"
  double settle_time = 1.0;      // s the goals must hold before the run stops early
  bool stop_when_done = true;    // stop once the goals are reached and held
  double deadlock_window = 5.0;  // s: reactive runs with no progress over this window deadlock
  double deadlock_distance = 0.02;  // m: "no progress" = no drone moved farther than this
  double record_interval = 0.0;  // s between recorded frames (0: every step)
  bool record = true;
  double separation_radius = 0.5;  // m: pairs closer than this are examined for the metrics
  NeighborMode neighbors = NeighborMode::Auto;
  // Grid mode keeps candidate lists with this margin (m) and rebuilds them only when some drone
  // may have used it up (moved, or changed velocity so that its wake swung, too far); 0 rebuilds
  // every step. Results do not depend on it, only the speed does.
  double neighbor_skin = 0.1;
  // Threads that share each step (0: automatic, one per hardware thread for kShareStepsFrom
  // drones or more). Results are identical for every thread count.
  int threads = 0;
  // Disturbance rejection with the thrust reserve (docs/simulator.md): the drone's own motion
  // command stays within the profile's limits; on top, a first-order estimate (time constant
  // `rejection_time_constant`) of the external acceleration (wind, noise) is cancelled, saturated
  // at the reserve (m/s^2; 0 disables). Calibrated on the Neural-Swarm flights.
  double rejection_time_constant = 0.125;
  double rejection_reserve_horizontal = 2.0;
  double rejection_reserve_vertical = 5.0;
  TrackingGains gains;
  DownwashParams downwash;
  void check() const;
};

struct Scenario {
  DroneParams drone;                        // one drone type for the whole swarm
  std::vector<Eigen::Vector3d> starts;      // initial positions (at rest)
  std::vector<Eigen::Vector3d> goals;       // for makespan / reactive controllers
  std::vector<SampledTrajectory> scripted;  // empty, or per drone (empty entry = controlled)
  void check() const;
};

RunResult simulate(const Scenario& scenario, Controller& controller, const SimConfig& config);

// Threads for a simulation of n drones with `requested` threads (0: automatic, one per hardware
// thread up to 8 from kShareStepsFrom drones on, 1 below, where sharing a step did not pay in
// bench/bench_sim_threads.py, bench/results/sim_architecture.txt; explicit counts are capped at n).
int threads_for(int requested, int drones);
constexpr int kShareStepsFrom = 200;

}  // namespace windres::sim
