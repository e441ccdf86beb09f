// Reservation grid storage: tiles in a hash map keyed by OcTreeKey vs in the leaves of an OctoMap
// octree. Workload: validate random formations (reserve every footprint run of every drone, the
// plan validation workload) and reserve tile by tile (the paper's brute-force workload).
// Prints seconds, cells and peak memory estimate per backend and the ratio octree / hash.
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>

#include "windres/grid/compatibility.hpp"
#include "windres/grid/formation_footprints.hpp"
#include "windres/grid/reservation_grid.hpp"
#include "../tests/cpp/test_support.hpp"

using namespace windres;

namespace {

std::vector<StraightLineMotion> random_flights(int n, double side, std::mt19937_64& rng, const MotionLimits& lim) {
  std::vector<StraightLineMotion> out;
  for (int i = 0; i < n; ++i)
    out.emplace_back(fixtures::random_point(rng, side, side, 0.5, 3.0),
                     fixtures::random_point(rng, side, side, 0.5, 3.0), lim);
  return out;
}

struct RunResult {
  double seconds;
  std::size_t cells;
  double megabytes;  // heap held by the grid once filled
};

template <class Grid>
RunResult reserve_runs(const GridSpec& spec, const std::vector<Footprint>& fps, std::size_t* reservations) {
  const std::size_t heap0 = mallinfo2().uordblks;
  const auto t0 = std::chrono::steady_clock::now();
  Grid grid(spec);
  std::size_t count = 0;
  for (std::size_t d = 0; d < fps.size(); ++d)
    for (BufferKind kind : {BufferKind::Safety, BufferKind::Wind})
      for (const StepRun& r : fps[d].runs(kind)) {
        const std::int64_t first = r.first == StepRun::kBeforeStart ? 0 : r.first;
        const std::int64_t last = r.last == StepRun::kAfterArrival ? fps[d].flight_steps + 1 : r.last;
        grid.reserve(unpack(r.cell), first, last, static_cast<int>(d), reservation_kind(kind, Compatibility::Full),
                     nullptr, true);
        ++count;
      }
  if (reservations) *reservations = count;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {seconds, grid.cell_count(), (mallinfo2().uordblks - heap0) / 1048576.0};
}

template <class Grid>
double reserve_tiles(const GridSpec& spec, const std::vector<Footprint>& fps) {
  const auto t0 = std::chrono::steady_clock::now();
  Grid grid(spec);
  for (std::size_t d = 0; d < fps.size(); ++d)
    for (const StepRun& r : fps[d].safety) {
      const std::int64_t first = r.first == StepRun::kBeforeStart ? 0 : r.first;
      const std::int64_t last = r.last == StepRun::kAfterArrival ? fps[d].flight_steps + 1 : r.last;
      for (std::int64_t s = first; s <= last; ++s)
        grid.reserve_tile(unpack(r.cell), s, static_cast<int>(d), ReservationKind::Exclusive);
    }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main() {
  const DroneProfile profile = fixtures::test_profile();
  const GridSpec spec(0.1, 0.1);
  std::printf("%6s %9s %9s | %11s %13s %6s | %12s %14s %6s | %8s %10s %6s\n", "drones", "runs", "cells", "hash runs s",
              "octree runs s", "ratio", "hash tiles s", "octree tiles s", "ratio", "hash MB", "octree MB", "ratio");
  for (int n : {10, 100, 1000}) {
    std::mt19937_64 rng(n);
    const double side = n <= 100 ? 5.0 : 5.0 * std::sqrt(n / 100.0);
    const auto fps = compute_footprints(profile, random_flights(n, side, rng, profile.limits()), spec, true, 0);
    std::size_t reservations = 0;
    // Best of 5 alternating runs: the machine is shared, the minimum is the least disturbed.
    RunResult hash{1e9, 0, 0}, tree{1e9, 0, 0};
    double hash_t = 1e9, tree_t = 1e9;
    for (int rep = 0; rep < 5; ++rep) {
      const RunResult h = reserve_runs<ReservationGrid>(spec, fps, &reservations);
      const RunResult o = reserve_runs<OctreeReservationGrid>(spec, fps, nullptr);
      if (h.seconds < hash.seconds) hash = h;
      if (o.seconds < tree.seconds) tree = o;
      hash_t = std::min(hash_t, reserve_tiles<ReservationGrid>(spec, fps));
      tree_t = std::min(tree_t, reserve_tiles<OctreeReservationGrid>(spec, fps));
    }
    std::printf("%6d %9zu %9zu | %11.4f %13.4f %6.2f | %12.4f %14.4f %6.2f | %8.1f %10.1f %6.2f\n", n, reservations,
                hash.cells, hash.seconds, tree.seconds, tree.seconds / hash.seconds, hash_t, tree_t, tree_t / hash_t,
                hash.megabytes, tree.megabytes, tree.megabytes / hash.megabytes);
    if (tree.cells != hash.cells) std::printf("  cell counts differ: %zu vs %zu\n", hash.cells, tree.cells);
  }
  std::printf("ratio = octree / hash (> 1: the hash is faster or smaller)\n");
  return 0;
}
