#pragma once
// The downwash at the drones (the vertical air velocity at each controlled drone) and the
// wind-buffer metric (whether a drone's centre is inside another's wind shape), for a range of
// receivers at the current state. Each receiver sums its sources in index order in both neighbour
// modes (the all-pairs reference visits every other drone; a jet that does not reach gives
// exactly zero), so both modes, and every cut of the swarm into ranges, give identical results.
#include <vector>

#include "windres/sim/downwash_model.hpp"
#include "windres/sim/drone_params.hpp"
#include "windres/sim/neighbor_lists.hpp"
#include "windres/sim/step_settings.hpp"
#include "windres/sim/swarm_state.hpp"

namespace windres::sim {

class WindField {
 public:
  WindField(const StepSettings& settings, const DownwashModel& model, const DroneParams& drone)
      : s_(settings), model_(model), drone_(drone) {}

  // For receivers [lists.begin, end): air[i] and one more step in wind_steps[i] where drone i is
  // in a wind buffer; from the candidate lists (grid mode, `lists` non-null) or all pairs.
  void at_receivers(const SwarmState& state, const ReceiverLists* lists, int begin, int end, std::vector<double>& air,
                    std::vector<long>& wind_steps) const;

 private:
  // Whether a receiver at offset d from source j is in j's wind buffer: its scaled box first.
  bool in_shape(const SwarmState& state, int j, const Eigen::Vector3d& d) const {
    const double scale = 1.0 + drone_.wind_growth_per_speed * state.speed[j];
    const double rad = s_.shape_r * scale;
    return d.x() >= -rad && d.x() <= rad && d.y() >= -rad && d.y() <= rad && d.z() >= s_.shape_zlo * scale &&
           d.z() <= s_.shape_zhi * scale && drone_.in_wind_buffer(d, state.speed[j]);
  }

  const StepSettings& s_;
  const DownwashModel& model_;
  const DroneParams& drone_;
};

}  // namespace windres::sim
