#pragma once
// Footprints of every drone of a formation plan, computed in parallel (windres/parallel.hpp).
#include <vector>

#include "windres/grid/footprint.hpp"

namespace windres {

std::vector<Footprint> compute_footprints(const DroneProfile& profile, const std::vector<StraightLineMotion>& motions,
                                          const GridSpec& grid, bool with_wind, int threads = 0);

}  // namespace windres
