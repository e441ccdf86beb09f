#pragma once
// Compatibility per pair of drones: a base mode, and the pairs held to partial compatibility
// (auto mode: a pair whose own start or goal poses put one drone inside the other's wind buffer,
// so that no schedule can keep them fully compatible). docs/planner.md, "Compatibility per pair".
#include <algorithm>
#include <cstdint>
#include <unordered_set>
#include <utility>
#include <vector>

#include "windres/grid/compatibility.hpp"

namespace windres {

class PairModes {
 public:
  PairModes(Compatibility base = Compatibility::Full) : base_(base) {}  // NOLINT: a uniform mode converts implicitly
  PairModes(Compatibility base, const std::vector<std::pair<int, int>>& relaxed) : base_(base) {
    for (const auto& [i, j] : relaxed) relax(i, j);
  }

  Compatibility base() const { return base_; }
  Compatibility of(int i, int j) const {
    return base_ == Compatibility::Full && relaxed_.count(key(i, j)) ? Compatibility::Partial : base_;
  }
  // True when every pair has the base mode.
  bool uniform() const { return base_ == Compatibility::Partial || relaxed_.empty(); }
  void relax(int i, int j) {
    if (i != j && relaxed_.insert(key(i, j)).second) pairs_.emplace_back(std::min(i, j), std::max(i, j));
  }
  const std::vector<std::pair<int, int>>& relaxed() const { return pairs_; }

 private:
  static std::uint64_t key(int i, int j) {
    const auto lo = static_cast<std::uint64_t>(std::min(i, j)), hi = static_cast<std::uint64_t>(std::max(i, j));
    return lo << 32 | hi;
  }
  Compatibility base_;
  std::unordered_set<std::uint64_t> relaxed_;
  std::vector<std::pair<int, int>> pairs_;
};

// The pairs poses alone keep from full compatibility, for an assignment that may still change
// (goal swapping): drone pairs wind-bound at their starts, goal rows wind-bound at the goals.
struct PoseBoundPairs {
  PoseBoundPairs(Compatibility base = Compatibility::Full) : base(base) {}  // NOLINT: converts implicitly
  PoseBoundPairs(Compatibility base, std::vector<std::pair<int, int>> start_drones,
                 std::vector<std::pair<int, int>> goal_rows)
      : base(base), start_drones(std::move(start_drones)), goal_rows(std::move(goal_rows)) {}
  Compatibility base;
  std::vector<std::pair<int, int>> start_drones;
  std::vector<std::pair<int, int>> goal_rows;

  // assignment: goal row of each drone.
  PairModes modes_for(const std::vector<int>& assignment) const {
    PairModes m(base, start_drones);
    if (goal_rows.empty()) return m;
    int rows = 0;
    for (int g : assignment) rows = std::max(rows, g + 1);
    std::vector<int> drone_at(rows, -1);
    for (std::size_t d = 0; d < assignment.size(); ++d) drone_at[assignment[d]] = static_cast<int>(d);
    for (const auto& [a, b] : goal_rows)
      if (a < rows && b < rows && drone_at[a] >= 0 && drone_at[b] >= 0) m.relax(drone_at[a], drone_at[b]);
    return m;
  }
};

}  // namespace windres
