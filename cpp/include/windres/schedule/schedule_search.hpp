#pragma once
// Algorithm 1 (paper Sec. VII-A): min-conflict local search over orderings of the drones with random
// restarts; each ordering gives start times by Theorem 1, t_{k_b} = max_{a<b}(t_{k_a} + delta_{k_a,k_b}).
#include <cstdint>
#include <string>
#include <vector>

#include "windres/schedule/pairwise_delays.hpp"

namespace windres {

struct ScheduleOptions {
  int k_max = 200;        // swaps without improvement before a restart
  int restarts = 8;       // Restart_max
  std::uint64_t seed = 0;
  // Theorem 1 needs t_{k_b} >= t_{k_a} + delta only for constrained pairs: a pair with both delays 0
  // is compatible at any offset. Ignoring such pairs (default) gives makespans no larger than the
  // paper's formula, which also forces every drone to start no earlier than all drones before it.
  bool independent_pairs = true;
  // Refine the grid's delays with exact geometry over intervals of this length (s); 0 disables
  // refinement (the paper's tile-only delays). See exact_compatibility.hpp.
  double exact_interval = 0.02;
};

struct Schedule {
  std::vector<std::int64_t> start_steps;  // per drone
  std::vector<int> order;                 // the ordering that produced them
  double makespan = 0.0;                  // max_i (t_i + |Traj_i|), seconds
  double lower_bound = 0.0;               // slowest drone's straight-line time
  long evaluations = 0;
  int improvements = 0;
};

// Throws std::runtime_error naming the blocking pairs when no valid ordering exists.
Schedule optimize_schedule(const DelayMatrix& delays, const std::vector<double>& durations, double step,
                           const ScheduleOptions& options);

// Start times of one ordering (Theorem 1); requires delta_{k_a,k_b} to exist for all a < b.
std::vector<std::int64_t> schedule_from_order(const DelayMatrix& delays, const std::vector<int>& order,
                                              bool independent_pairs);

}  // namespace windres
