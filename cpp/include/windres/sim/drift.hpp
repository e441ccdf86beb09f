#pragma once
// How far drones moved and how much their velocities changed since the last build of the
// neighbour lists (what decides the next build): maxima, so the drifts of parts of the swarm
// combine exactly, in any order.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace windres::sim {

struct Drift {
  double moved = 0.0;   // largest displacement along an axis
  double moved2 = 0.0;  // largest squared displacement
  double turned = 0.0;  // largest change of a horizontal velocity component
  double sped = 0.0;    // largest squared velocity change (scales the wind shapes)
  void add(const Eigen::Vector3d& dp, const Eigen::Vector3d& dv) {
    moved = std::max(moved, dp.cwiseAbs().maxCoeff());
    moved2 = std::max(moved2, dp.squaredNorm());
    turned = std::max({turned, std::abs(dv.x()), std::abs(dv.y())});
    sped = std::max(sped, dv.squaredNorm());
  }
  void merge(const Drift& o) {
    moved = std::max(moved, o.moved);
    moved2 = std::max(moved2, o.moved2);
    turned = std::max(turned, o.turned);
    sped = std::max(sped, o.sped);
  }
};

}  // namespace windres::sim
