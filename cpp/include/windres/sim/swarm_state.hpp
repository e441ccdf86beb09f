#pragma once
// The state of every drone at one step. A simulation keeps two: the current one, which the wind
// and the pair metrics read, and the next one, which the integration writes.
#include <Eigen/Core>
#include <vector>

namespace windres::sim {

struct SwarmState {
  std::vector<Eigen::Vector3d> p, v;
  std::vector<double> speed;  // |v| by drone, kept where the drones have a wind shape (it scales with speed)
};

}  // namespace windres::sim
