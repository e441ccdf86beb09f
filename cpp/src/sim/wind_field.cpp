#include "windres/sim/wind_field.hpp"

namespace windres::sim {

void WindField::at_receivers(const SwarmState& state, const ReceiverLists* lists, int begin, int end,
                             std::vector<double>& air, std::vector<long>& wind_steps) const {
  const auto& q = state.p;
  const auto& u = state.v;
  for (int i = begin; i < end; ++i) {
    const Eigen::Vector3d& qi = q[i];
    double a = 0.0;
    bool windy = false;
    if (lists) {
      const int k = i - lists->begin;
      if (s_.wind)  // the lists hold no sources for scripted drones
        for (int c = lists->jet_begin[k]; c < lists->jet_begin[k + 1]; ++c) {
          const int j = lists->jet_sources[c];
          a += model_.air_z(q[j], u[j], qi);
        }
      if (s_.shape)
        for (int c = lists->shape_begin[k]; c < lists->shape_begin[k + 1] && !windy; ++c) {
          const int j = lists->shape_sources[c];
          windy = in_shape(state, j, qi - q[j]);
        }
    } else {  // the all-pairs reference (each jet's reach box first: outside it the jet is zero)
      if (s_.wind && !s_.scripted[i])
        for (int j = 0; j < s_.n; ++j)
          if (j != i && model_.in_reach(qi - q[j], u[j])) a += model_.air_z(q[j], u[j], qi);
      if (s_.shape)
        for (int j = 0; j < s_.n && !windy; ++j)
          if (j != i) windy = in_shape(state, j, qi - q[j]);
    }
    air[i] = a;
    if (windy) ++wind_steps[i];
  }
}

}  // namespace windres::sim
