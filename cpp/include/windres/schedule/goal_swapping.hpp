#pragma once
// Algorithm 2 (paper Sec. VII-B): minimise the makespan by swapping the goals of pairs of drones
// (after Wang and Rubenstein's goal swapping), rescheduling with Algorithm 1 after each swap and
// keeping a swap only when the makespan drops.
#include <cstdint>
#include <vector>

#include "windres/schedule/formation.hpp"

namespace windres {

struct GoalSwapOptions {
  int k_max = 40;          // swaps without improvement before stopping
  int candidates = 40;     // pairs tested against the goal swapping rule per step
  std::uint64_t seed = 0;
  ScheduleOptions schedule;
};

struct GoalSwapResult {
  std::vector<int> assignment;  // goal row per drone
  Schedule schedule;
  int swaps_tried = 0;          // swaps that satisfied the rule and were rescheduled
  int swaps_kept = 0;
  double initial_makespan = 0.0;
};

// The goal swapping rule for drones a and b given their current start times: do their swapped
// flights, started in the better order from the earlier of the two start times with the pairwise
// delay between them, finish the pair earlier than now? Returns the pair's new finish time, or a
// negative value when the rule is not satisfied.
double goal_swap_gain(const Formation& f, int a, int b, double t_a, double t_b, const Eigen::Vector3d& goal_a,
                      const Eigen::Vector3d& goal_b, const PairModes& mode, double exact_interval);

// Algorithm 2 on `formation` (modified in place: it ends with the best assignment's motions).
// goals: (m, 3) goal rows; assignment: goal row per drone, initially that of the formation;
// bound: the compatibility of each pair follows the assignment (pairs wind-bound at their goals).
GoalSwapResult optimize_by_goal_swapping(Formation& formation, const Formation::Points& goals,
                                         std::vector<int> assignment, const PoseBoundPairs& bound,
                                         const GoalSwapOptions& options);

}  // namespace windres
