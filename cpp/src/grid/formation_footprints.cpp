#include "windres/grid/formation_footprints.hpp"

#include "windres/parallel.hpp"

namespace windres {

std::vector<Footprint> compute_footprints(const DroneProfile& profile, const std::vector<StraightLineMotion>& motions,
                                          const GridSpec& grid, bool with_wind, int threads) {
  std::vector<Footprint> out(motions.size());
  parallel_for(motions.size(), threads,
               [&](std::size_t i) { out[i] = compute_footprint(profile, motions[i], grid, with_wind); });
  return out;
}

}  // namespace windres
