#pragma once
// Footprints of every drone of a formation plan, computed in parallel.
#include <functional>
#include <vector>

#include "windres/grid/footprint.hpp"

namespace windres {

std::vector<Footprint> compute_footprints(const DroneProfile& profile, const std::vector<StraightLineMotion>& motions,
                                          const GridSpec& grid, bool with_wind, int threads = 0);

// Run `body(i)` for i in [0, n) on `threads` workers (0: hardware concurrency).
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body);

}  // namespace windres
