#include "windres/sim/potential_field.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "windres/sim/tracking_controller.hpp"

namespace windres::sim {

PotentialField::PotentialField(const DroneParams& drone, Options options) : drone_(drone), opt_(options) {
  if (!(opt_.k_attract > 0.0) || !(opt_.k_repulse >= 0.0) || !(opt_.influence > 0.0) || !(opt_.vertical_scale > 0.0) ||
      !(opt_.arrive_radius > 0.0) || !(opt_.max_speed >= 0.0))
    throw std::invalid_argument(
        "apf: k_attract, influence, vertical_scale, arrive_radius must be > 0 and k_repulse >= 0 (k_repulse = " +
        std::to_string(opt_.k_repulse) + ")");
}

void PotentialField::command(const WorldState& world, std::vector<Command>& out) {
  const int n = world.size();
  const double d0 = opt_.influence, vs = opt_.vertical_scale;
  for (int i = 0; i < n; ++i) {
    if (world.scripted[i]) continue;
    Command& c = out[i];
    c.acceleration.setZero();
    const Eigen::Vector3d& p = world.positions[i];
    Eigen::Vector3d rep = Eigen::Vector3d::Zero();
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      Eigen::Vector3d d = p - world.positions[j];
      d.z() /= vs;
      const double dist = d.norm();
      if (dist >= d0 || dist < 1e-9) continue;
      // -grad of w (1/d - 1/d0)^2 / 2 with respect to p, in stretched coordinates.
      Eigen::Vector3d g = opt_.k_repulse * (1.0 / dist - 1.0 / d0) / (dist * dist) * (d / dist);
      g.z() /= vs;
      rep += g;
    }
    const Eigen::Vector3d to_goal = world.goals[i] - p;
    if (to_goal.norm() < opt_.arrive_radius && rep.norm() < 1e-3) {
      c.track_position = true;
      c.position = world.goals[i];
      c.velocity.setZero();
      continue;
    }
    const Eigen::Vector3d att =
        clamp_split(opt_.k_attract * to_goal, drone_.limits.v_horizontal, drone_.limits.v_vertical);
    c.track_position = false;
    c.velocity = clamp_split(att + rep, drone_.limits.v_horizontal, drone_.limits.v_vertical);
    if (opt_.max_speed > 0.0 && c.velocity.norm() > opt_.max_speed) c.velocity *= opt_.max_speed / c.velocity.norm();
  }
}

}  // namespace windres::sim
