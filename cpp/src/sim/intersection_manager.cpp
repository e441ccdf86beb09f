#include "windres/sim/intersection_manager.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "windres/motion/straight_line_motion.hpp"
#include "windres/sim/tracking_controller.hpp"

namespace windres::sim {

IntersectionManager::IntersectionManager(const DroneParams& drone, Options options) : drone_(drone), opt_(options) {
  if (!(opt_.speed_scale > 0.0) || !(opt_.lookahead_scale >= 0.0) || !(opt_.arrive_radius > 0.0))
    throw std::invalid_argument("im: speed_scale and arrive_radius must be > 0 and lookahead_scale >= 0, got " +
                                std::to_string(opt_.speed_scale) + ", " + std::to_string(opt_.arrive_radius) + ", " +
                                std::to_string(opt_.lookahead_scale));
}

bool IntersectionManager::blocks(const Eigen::Vector3d& p, const Eigen::Vector3d& dir, double length,
                                 const Eigen::Vector3d& q) const {
  const Eigen::Vector3d d = q - p;
  if (d.dot(dir) <= 0.0) return false;  // behind or beside: not in the way ahead
  const double R = 2.0 * drone_.safety_radius, H = drone_.safety_height;
  // Interval of u in [0, length] where |d_z - u dir_z| < H ...
  double lo = 0.0, hi = length;
  if (std::abs(dir.z()) < 1e-12) {
    if (std::abs(d.z()) >= H) return false;
  } else {
    double u1 = (d.z() - H) / dir.z(), u2 = (d.z() + H) / dir.z();
    if (u1 > u2) std::swap(u1, u2);
    lo = std::max(lo, u1);
    hi = std::min(hi, u2);
  }
  if (lo > hi) return false;
  // ... and the horizontal distance |d_xy - u dir_xy| < R: a u^2 - 2 b u + c < 0.
  const double a = dir.x() * dir.x() + dir.y() * dir.y();
  const double b = d.x() * dir.x() + d.y() * dir.y();
  const double c = d.x() * d.x() + d.y() * d.y() - R * R;
  if (a < 1e-12) return c < 0.0;
  const double disc = b * b - a * c;
  if (disc <= 0.0) return false;
  const double s = std::sqrt(disc);
  const double r1 = (b - s) / a, r2 = (b + s) / a;
  return std::max(lo, r1) < std::min(hi, r2);
}

void IntersectionManager::command(const WorldState& world, std::vector<Command>& out) {
  const int n = world.size();
  stopped_.assign(n, 0);
  const auto& L = drone_.limits;
  std::vector<Eigen::Vector3d> dir(n, Eigen::Vector3d::Zero());
  std::vector<double> lookahead(n, 0.0), reach(n, 0.0), goal_dist(n, 0.0), cruise(n, 0.0), accel(n, 0.0);
  std::vector<char> moving(n, 0);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& vj = world.velocities[i];
    const double sj = vj.norm();
    if (sj > 1e-6) {
      const Eigen::Vector3d u = vj / sj;
      const double a = StraightLineMotion::line_limit(u, L.a_horizontal, L.a_vertical);
      reach[i] = std::max(sj * sj / (2.0 * a), drone_.stopping_distance(vj));
    }
    if (world.scripted[i]) continue;
    const Eigen::Vector3d to_goal = world.goals[i] - world.positions[i];
    goal_dist[i] = to_goal.norm();
    if (goal_dist[i] < opt_.arrive_radius) continue;
    moving[i] = 1;
    dir[i] = to_goal / goal_dist[i];
    cruise[i] = opt_.speed_scale * StraightLineMotion::line_limit(dir[i], L.v_horizontal, L.v_vertical);
    accel[i] = StraightLineMotion::line_limit(dir[i], L.a_horizontal, L.a_vertical);
    // The stopping distance the simulated drone really needs (the profile's table may assume
    // harder braking than the limits allow), plus one safety radius.
    const double kinematic = cruise[i] * cruise[i] / (2.0 * accel[i]);
    lookahead[i] = opt_.lookahead_scale *
                   (std::max(kinematic, drone_.stopping_distance(cruise[i] * dir[i])) + drone_.safety_radius);
  }
  // body(i, j): j's safety cylinder is in i's way; sweep(i, j): j's safety buffer (its cylinder
  // swept along its velocity over its stopping distance, docs/architecture.md section 2, sampled) is.
  auto sweep_blocks = [&](int i, int j) {
    const double sj = world.velocities[j].norm();
    if (reach[j] <= 0.0 || sj <= 1e-6) return false;
    const Eigen::Vector3d u = world.velocities[j] / sj;
    const int samples = 1 + static_cast<int>(std::ceil(reach[j] / drone_.safety_radius));
    for (int k = 1; k <= samples; ++k)
      if (blocks(world.positions[i], dir[i], lookahead[i], world.positions[j] + reach[j] * k / samples * u))
        return true;
    return false;
  };
  const double margin = 2.0 * drone_.safety_radius + drone_.safety_height;
  for (int i = 0; i < n; ++i) {
    if (world.scripted[i]) continue;
    Command& c = out[i];
    c.acceleration.setZero();
    if (!moving[i]) {
      c.track_position = true;
      c.position = world.goals[i];
      c.velocity.setZero();
      continue;
    }
    bool blocked = false;
    if (lookahead[i] > 0.0)
      for (int j = 0; j < n && !blocked; ++j) {
        if (j == i) continue;
        const double bound = lookahead[i] + reach[j] + margin;
        if ((world.positions[j] - world.positions[i]).squaredNorm() > bound * bound) continue;
        if (blocks(world.positions[i], dir[i], lookahead[i], world.positions[j])) {
          blocked = true;
        } else if (sweep_blocks(i, j)) {
          // Both in each other's way through their sweeps at a crossing (not head-on, where both
          // stop): the lower index goes first.
          const bool crossing = moving[j] && dir[i].dot(dir[j]) > -0.7;
          const bool mutual = crossing && lookahead[j] > 0.0 && sweep_blocks(j, i);
          if (!(mutual && i < j)) blocked = true;
        }
      }
    c.track_position = false;
    if (blocked) {
      stopped_[i] = 1;
      c.velocity.setZero();
    } else {
      c.velocity = std::min(cruise[i], std::sqrt(2.0 * accel[i] * goal_dist[i])) * dir[i];
    }
  }
}

}  // namespace windres::sim
