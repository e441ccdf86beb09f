#pragma once
// Outcome of one simulation run (Sec. VIII, Experiment 1: "when all drones arrive at the goal poses,
// the simulator will report the total execution time of the simulation as the makespan"), plus the
// safety measures the comparison needs: collisions, minimum separation, time in wind buffers,
// deadlock and time-out flags.
#include <limits>
#include <string>
#include <vector>

#include "windres/sim/huge_page_allocator.hpp"

namespace windres::sim {

// One collision episode: the bodies of drones i < j overlap from t_begin to t_end.
struct Collision {
  int i = 0, j = 0;
  double t_begin = 0.0, t_end = 0.0;
  double min_distance = 0.0;  // smallest centre distance during the episode
};

struct RunResult {
  int n = 0;
  double dt = 0.0;
  // Recorded frames: times (F), positions and velocities flattened as [frame][drone][axis].
  using Buffer = std::vector<double, HugePageAllocator<double>>;
  Buffer times, positions, velocities;

  double makespan = std::numeric_limits<double>::quiet_NaN();  // NaN if the goals were not reached
  bool reached = false;     // every controlled drone within tolerance of its goal, and stayed
  bool deadlock = false;    // reactive controller: nobody made progress for a whole window
  double deadlock_time = std::numeric_limits<double>::quiet_NaN();
  bool timed_out = false;   // max_time reached without reaching the goals
  double end_time = 0.0;    // simulated time at the end of the run
  long steps = 0;
  double wall_seconds = 0.0;  // wall-clock time spent in the simulation loop (for benchmarks)
  long neighbor_builds = 0;   // steps that rebuilt the neighbour grid and candidate lists (grid mode)

  std::vector<Collision> collisions;
  // Smallest centre distance between any two drones over the run, if some pair came closer than
  // the metric radius (SimConfig::separation_radius); +inf otherwise.
  double min_separation = std::numeric_limits<double>::infinity();
  int min_separation_i = -1, min_separation_j = -1;
  double min_separation_time = std::numeric_limits<double>::quiet_NaN();
  // Per drone: seconds its centre spent inside another drone's wind buffer (profile wind shape).
  std::vector<double> wind_time;
  std::string controller;
};

}  // namespace windres::sim
