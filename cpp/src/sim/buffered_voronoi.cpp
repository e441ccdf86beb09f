#include "windres/sim/buffered_voronoi.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "windres/sim/tracking_controller.hpp"

namespace windres::sim {

BufferedVoronoi::BufferedVoronoi(const DroneParams& drone, Options options) : drone_(drone), opt_(options) {
  if (!(opt_.ellipsoid_radii.minCoeff() > 0.0) || !(opt_.horizon > 0.0) || !(opt_.max_speed > 0.0) ||
      !(opt_.sidestep_threshold >= 0.0) || !(opt_.tolerance > 0.0) || opt_.max_iterations < 1 || !(opt_.gain > 0.0))
    throw std::invalid_argument("bvc: ellipsoid radii, horizon, max_speed, tolerance, gain must be > 0 (max_speed = " +
                                std::to_string(opt_.max_speed) + ")");
}

void BufferedVoronoi::build_cell(const Eigen::Vector3d& self, const std::vector<Eigen::Vector3d>& peers,
                                 std::vector<Eigen::Vector3d>& A, std::vector<double>& b) const {
  A.clear();
  b.clear();
  const Eigen::Vector3d inv = opt_.ellipsoid_radii.cwiseInverse();
  for (const auto& q : peers) {
    const Eigen::Vector3d stretched = (q - self).cwiseProduct(inv);
    const double dist = stretched.norm();
    if (dist < 1e-12) continue;
    const Eigen::Vector3d a = stretched.cwiseProduct(inv) / dist;  // normal in world coordinates
    const double offset = dist / 2.0 - 1.0;
    const double scale = 1.0 / a.norm();
    A.push_back(a * scale);
    b.push_back(offset * scale);
  }
  const double max_dist = opt_.horizon * std::min({opt_.max_speed, drone_.limits.v_horizontal});
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[k] = 1.0;
    A.push_back(e);
    b.push_back(max_dist);
    A.push_back(-e);
    b.push_back(max_dist);
  }
}

bool BufferedVoronoi::inside(const Eigen::Vector3d& x, const std::vector<Eigen::Vector3d>& A,
                             const std::vector<double>& b, double tol) {
  for (size_t r = 0; r < A.size(); ++r)
    if (A[r].dot(x) > b[r] + tol) return false;
  return true;
}

double BufferedVoronoi::ray_scale(const Eigen::Vector3d& dir, const std::vector<Eigen::Vector3d>& A,
                                  const std::vector<double>& b) {
  double s = std::numeric_limits<double>::infinity();
  for (size_t r = 0; r < A.size(); ++r) {
    const double ad = A[r].dot(dir);
    if (ad > 0.0) s = std::min(s, b[r] / ad);
  }
  return s;
}

bool BufferedVoronoi::project(const Eigen::Vector3d& x, const std::vector<Eigen::Vector3d>& A,
                              const std::vector<double>& b, Eigen::Vector3d& out) const {
  // Dykstra's algorithm for the projection onto an intersection of half-spaces (unit normals).
  const size_t m = A.size();
  std::vector<Eigen::Vector3d> corr(m, Eigen::Vector3d::Zero());
  Eigen::Vector3d y = x;
  for (int it = 0; it < opt_.max_iterations; ++it) {
    double change = 0.0;
    for (size_t r = 0; r < m; ++r) {
      const Eigen::Vector3d z = y + corr[r];
      const double viol = A[r].dot(z) - b[r];
      const Eigen::Vector3d proj = viol > 0.0 ? (z - viol * A[r]).eval() : z;
      corr[r] = z - proj;
      change = std::max(change, (proj - y).squaredNorm());
      y = proj;
    }
    if (change < opt_.tolerance * opt_.tolerance) break;
  }
  out = y;
  return inside(y, A, b, 10.0 * opt_.tolerance);
}

void BufferedVoronoi::command(const WorldState& world, std::vector<Command>& out) {
  const int n = world.size();
  if (static_cast<int>(last_feasible_.size()) != n) {
    last_feasible_.assign(n, Eigen::Vector3d::Zero());
    initialised_.assign(n, 0);
  }
  const double v_cap = std::min(opt_.max_speed, drone_.limits.v_horizontal);
  const Eigen::Vector3d inv = opt_.ellipsoid_radii.cwiseInverse();
  // Peers beyond this stretched distance give half-spaces outside the horizon box (redundant).
  const double box = opt_.horizon * v_cap;
  const double relevant = 2.0 * (1.0 + std::sqrt(3.0) * box * inv.maxCoeff());
  std::vector<Eigen::Vector3d> peers, A;
  std::vector<double> b;
  for (int i = 0; i < n; ++i) {
    if (world.scripted[i]) continue;
    Command& c = out[i];
    c.acceleration.setZero();
    const Eigen::Vector3d& p = world.positions[i];
    if (!initialised_[i]) {
      last_feasible_[i] = p;
      initialised_[i] = 1;
    }
    peers.clear();
    for (int j = 0; j < n; ++j)
      if (j != i && (world.positions[j] - p).cwiseProduct(inv).norm() < relevant) peers.push_back(world.positions[j]);
    build_cell(p, peers, A, b);

    const Eigen::Vector3d goal_rel = world.goals[i] - p;
    Eigen::Vector3d g = goal_rel;
    Eigen::Vector3d set_rel;
    bool feasible = inside(Eigen::Vector3d::Zero(), A, b, 10.0 * opt_.tolerance);
    if (feasible) {
      const double scale = ray_scale(g, A, b);
      if (scale < 1.0) {  // the segment to the goal leaves the cell: maybe side-step, then project
        const double dist_from_wall = scale * g.norm();
        if (opt_.sidestep_threshold > 0.0 && dist_from_wall <= opt_.sidestep_threshold) {
          const Eigen::Vector3d side = g.cross(Eigen::Vector3d::UnitZ());
          const double amount = std::pow(1.0 - dist_from_wall / opt_.sidestep_threshold, 2);
          g += amount * side;
        }
        feasible = project(g, A, b, set_rel);
      } else {
        set_rel = g;
      }
    }
    Eigen::Vector3d set_point;
    if (feasible) {
      set_point = p + set_rel;
      last_feasible_[i] = set_point;
    } else {
      set_point = last_feasible_[i];
    }
    if ((set_point - world.goals[i]).norm() < 1e-9 && goal_rel.norm() < opt_.arrive_radius) {
      c.track_position = true;
      c.position = set_point;
      c.velocity.setZero();
      continue;
    }
    Eigen::Vector3d vel = opt_.gain * (set_point - p);
    if (vel.norm() > v_cap) vel *= v_cap / vel.norm();
    c.track_position = false;
    c.velocity = clamp_split(vel, drone_.limits.v_horizontal, drone_.limits.v_vertical);
  }
}

}  // namespace windres::sim
