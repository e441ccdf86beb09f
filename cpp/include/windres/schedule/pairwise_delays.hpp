#pragma once
// Pairwise minimum delays delta_ij (paper Sec. VII-A; docs/planner.md, stage 4): with t_i = 0, the least
// delay (in grid steps) such that drone j starting at ANY delay >= delta_ij is compatible with i.
//
// Instead of the paper's brute force (raise the delay and re-reserve every tile), the delay follows
// from the footprints directly: j shifted by m steps clashes with i in a cell c iff their step runs
// overlap, and the largest clashing shift in c is last_i(c) - first_j(c). So
//   delta_ij = max(0, 1 + max over clashing cells of (last_i(c) - first_j(c))),
// which does not exist when i parks on a cell j needs later or j waits on a cell i crosses.
// Only pairs whose footprints share cells are visited (an inverted index over cells).
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "windres/grid/compatibility.hpp"
#include "windres/grid/footprint.hpp"
#include "windres/schedule/pair_modes.hpp"

namespace windres {

// delta_ij for every pair, stored sparsely: a row per drone holds its nonzero delays (a show of
// 16,000 drones has about 10^2 constrained partners per drone, not 16,000). Fill with raise() /
// set(), then finalize() before reading.
class DelayMatrix {
 public:
  static constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::max();  // delta does not exist
  // A constrained partner of drone i and delta(partner, i), the least delay of i after it.
  struct Partner {
    int drone;
    std::int64_t delay;
  };

  DelayMatrix() = default;
  explicit DelayMatrix(int n) : n_(n), rows_(n), pending_(n), neighbours_(n), incoming_(n) {}

  int size() const { return n_; }
  std::int64_t at(int i, int j) const;  // 0 where no delay was raised or set
  bool exists(int i, int j) const { return at(i, j) != kNone; }
  // Drone i must fly before j: no delta_ji exists (j cannot start before i at all).
  bool must_precede(int i, int j) const { return !exists(j, i); }
  void raise(int i, int j, std::int64_t v) {  // delta_ij = max(delta_ij, v)
    if (v > 0) pending_[i].push_back(Entry{j, v});
  }
  void set(int i, int j, std::int64_t v);
  // A pair is constrained unless both delays are 0 (then any relative start offset is compatible).
  bool constrained(int i, int j) const { return at(i, j) != 0 || at(j, i) != 0; }
  const std::vector<int>& neighbours(int i) const { return neighbours_[i]; }  // constrained partners, ascending
  const std::vector<Partner>& incoming(int i) const { return incoming_[i]; }  // the same, with delta(partner, i)
  void finalize();  // merges what was raised and builds the partner lists
  std::size_t constrained_pairs() const;

 private:
  struct Entry {
    int j;
    std::int64_t v;
  };
  void compact(int i);
  int n_ = 0;
  std::vector<std::vector<Entry>> rows_;     // sorted by j, no duplicates
  std::vector<std::vector<Entry>> pending_;  // raised since the last compaction
  std::vector<std::vector<int>> neighbours_;
  std::vector<std::vector<Partner>> incoming_;
};

// Each pair clashes under its own mode (relaxed pairs of `modes` under partial compatibility).
DelayMatrix pairwise_delays(const std::vector<Footprint>& footprints, const PairModes& modes);

// The paper's method, kept as a reference: for delay m = 0, 1, ..., flight_steps_i + 1 reserve every
// tile of both profiles in a fresh reservation grid. Returns nullopt when delta does not exist.
std::optional<std::int64_t> brute_force_delay(const Footprint& fi, const Footprint& fj, const GridSpec& grid,
                                              Compatibility mode);

}  // namespace windres
