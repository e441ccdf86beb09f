#pragma once
// The pair metrics of a run: the smallest separation and the collision episodes. Each step the
// pairs closer than the separation radius are collected in parts (a range of the grid's near
// pairs, or rows of the all-pairs triangle), then booked into the result part by part; the outcome
// does not depend on the parts or their order (ties in distance go to the smaller pair).
#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "windres/sim/neighbor_lists.hpp"
#include "windres/sim/run_result.hpp"
#include "windres/sim/step_settings.hpp"

namespace windres::sim {

struct ClosePair {
  int i, j;
  double dist;
  bool collide;  // bodies overlap
};

// Appends the pairs closer than the separation radius among the listed ones that were at most `cut`
// apart at the build (grid mode), or among (i, j > i) for rows i in [row_begin, row_end) (all pairs).
void collect_listed_pairs(const StepSettings& s, const std::vector<Eigen::Vector3d>& q, const NearPairs& near,
                          double cut, std::vector<ClosePair>& out);
void collect_pair_rows(const StepSettings& s, const std::vector<Eigen::Vector3d>& q, int row_begin, int row_end,
                       std::vector<ClosePair>& out);
// Row bounds cutting the all-pairs triangle of n drones into `parts` runs of about equal pair counts.
std::vector<int> triangle_rows(int n, int parts);

class PairBook {
 public:
  // Books one part of the close pairs of step `step` (at time t).
  void book(const std::vector<ClosePair>& close, double t, long step, RunResult& res);
  // Ends the episodes of the pairs that were not booked in step `step`.
  void close_step(long step);
  // Orders the collisions by start time, then pair (whatever the neighbour search).
  static void sort_collisions(RunResult& res);

 private:
  struct OpenCollision {
    int index;
    long last_step;
  };
  std::unordered_map<std::uint64_t, OpenCollision> open_;
};

}  // namespace windres::sim
