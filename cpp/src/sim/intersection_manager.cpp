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
  for (int i = 0; i < n; ++i) {
    if (world.scripted[i]) continue;
    Command& c = out[i];
    const Eigen::Vector3d to_goal = world.goals[i] - world.positions[i];
    const double dist = to_goal.norm();
    c.acceleration.setZero();
    if (dist < opt_.arrive_radius) {
      c.track_position = true;
      c.position = world.goals[i];
      c.velocity.setZero();
      continue;
    }
    const Eigen::Vector3d dir = to_goal / dist;
    const double v_line = opt_.speed_scale * StraightLineMotion::line_limit(dir, L.v_horizontal, L.v_vertical);
    const double a_line = StraightLineMotion::line_limit(dir, L.a_horizontal, L.a_vertical);
    const double lookahead = opt_.lookahead_scale * (drone_.stopping_distance(v_line * dir) + drone_.safety_radius);
    bool blocked = false;
    if (lookahead > 0.0)
      for (int j = 0; j < n && !blocked; ++j)
        if (j != i && blocks(world.positions[i], dir, lookahead, world.positions[j])) blocked = true;
    c.track_position = false;
    if (blocked) {
      stopped_[i] = 1;
      c.velocity.setZero();
    } else {
      const double speed = std::min(v_line, std::sqrt(2.0 * a_line * dist));
      c.velocity = speed * dir;
    }
  }
}

}  // namespace windres::sim
