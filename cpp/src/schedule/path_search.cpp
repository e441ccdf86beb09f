#include "windres/schedule/path_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>

namespace windres {

double path_duration(const std::vector<Eigen::Vector3d>& waypoints, const MotionLimits& limits) {
  double t = 0.0;
  for (std::size_t k = 0; k + 1 < waypoints.size(); ++k)
    t += StraightLineMotion(waypoints[k], waypoints[k + 1], limits).duration();
  return t;
}

namespace {

using Path = std::vector<Eigen::Vector3d>;
using Index3 = Eigen::Array<long, 3, 1>;

bool path_clear(const StaticClearance& c, const Path& p, const std::vector<Hover>& hovers, const Box& room) {
  for (std::size_t k = 1; k + 1 < p.size(); ++k)
    if (!room.contains(p[k]) || !c.pose_clear(p[k], hovers)) return false;
  for (std::size_t k = 0; k + 1 < p.size(); ++k)
    if (!c.flight_clear(p[k], p[k + 1], hovers)) return false;
  return true;
}

}  // namespace

// A waypoint beside or above/below the middle of the line, a lane beside the line (step out, fly
// parallel, step in), an altitude layer (climb or sink, fly, return).
std::vector<std::vector<Eigen::Vector3d>> standard_detours(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                           const MotionLimits& limits) {
  using Path = std::vector<Eigen::Vector3d>;
  Eigen::Vector3d along(b.x() - a.x(), b.y() - a.y(), 0.0);
  if (along.norm() < 1e-9) along = Eigen::Vector3d::UnitX();
  along.normalize();
  const Eigen::Vector3d side(-along.y(), along.x(), 0.0), up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d mid = 0.5 * (a + b);
  std::vector<Path> out;
  for (double s : {0.3, 0.5, 0.8, 1.2})
    for (double sign : {1.0, -1.0}) {
      out.push_back({a, mid + sign * s * side, b});
      out.push_back({a, mid + sign * s * up, b});
      out.push_back({a, a + sign * s * side, b + sign * s * side, b});
      out.push_back({a, a + sign * s * up, b + sign * s * up, b});
    }
  for (double h : {0.9, 1.3})
    for (double sign : {1.0, -1.0}) out.push_back({a, a + sign * h * up, b + sign * h * up, b});
  std::vector<std::pair<double, std::size_t>> by_time;
  for (std::size_t k = 0; k < out.size(); ++k) by_time.emplace_back(path_duration(out[k], limits), k);
  std::sort(by_time.begin(), by_time.end());
  std::vector<Path> sorted;
  for (const auto& [t, k] : by_time) sorted.push_back(out[k]);
  return sorted;
}

namespace {

class Lattice {
 public:
  Lattice(const Box& room, double spacing, long max_nodes) : low_(room.low) {
    const Eigen::Vector3d size = room.high - room.low;
    h_ = std::max(spacing, std::cbrt(std::max(size.prod(), 1e-9) / static_cast<double>(max_nodes)));
    for (int a = 0; a < 3; ++a) dims_[a] = std::max(1L, static_cast<long>(std::floor(size[a] / h_ + 1e-9)) + 1);
    blocked_.assign(static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]), 0);
  }
  long count() const { return static_cast<long>(blocked_.size()); }
  Eigen::Vector3d at(long id) const {
    const long x = id % dims_[0], y = (id / dims_[0]) % dims_[1], z = id / (dims_[0] * dims_[1]);
    return low_ + h_ * Eigen::Vector3d(x, y, z);
  }
  long id(long x, long y, long z) const {
    if (x < 0 || y < 0 || z < 0 || x >= dims_[0] || y >= dims_[1] || z >= dims_[2]) return -1;
    return x + dims_[0] * (y + dims_[1] * z);
  }
  Index3 index_of(const Eigen::Vector3d& p) const { return ((p - low_) / h_).array().round().cast<long>(); }
  // Blocks every node where a hover clashes with one of the hovers.
  void block(const StaticClearance& c, const std::vector<Hover>& hovers) {
    for (const Hover& hv : hovers) {
      const Eigen::Vector3d r(c.hover_reach_xy(), c.hover_reach_xy(), c.hover_reach_z());
      const Index3 lo = ((hv.at - r - low_) / h_).array().floor().cast<long>();
      const Index3 hi = ((hv.at + r - low_) / h_).array().ceil().cast<long>();
      for (long z = std::max(0L, lo.z()); z <= std::min(dims_[2] - 1, hi.z()); ++z)
        for (long y = std::max(0L, lo.y()); y <= std::min(dims_[1] - 1, hi.y()); ++y)
          for (long x = std::max(0L, lo.x()); x <= std::min(dims_[0] - 1, hi.x()); ++x) {
            const long n = id(x, y, z);
            if (!blocked_[n] && c.hover_clash(at(n), hv.at, hv.mode)) blocked_[n] = 1;
          }
    }
  }
  bool free(long n) const { return n >= 0 && !blocked_[n]; }
  double spacing() const { return h_; }
  long dim(int a) const { return dims_[a]; }

 private:
  Eigen::Vector3d low_;
  double h_ = 0.1;
  long dims_[3] = {1, 1, 1};
  std::vector<std::uint8_t> blocked_;
};

// Climbing is half as fast as flying level (for the default profile): weight vertical steps.
double step_cost(const Eigen::Vector3d& d, double vertical_weight) {
  return std::sqrt(d.x() * d.x() + d.y() * d.y() + vertical_weight * vertical_weight * d.z() * d.z());
}

// A free node near p that p can fly to directly.
long attach(const Lattice& g, const StaticClearance& c, const Eigen::Vector3d& p, const std::vector<Hover>& hovers) {
  const Index3 i = g.index_of(p);
  long best = -1;
  double best_d = 1e300;
  for (long dz = -1; dz <= 1; ++dz)
    for (long dy = -1; dy <= 1; ++dy)
      for (long dx = -1; dx <= 1; ++dx) {
        const long n = g.id(i.x() + dx, i.y() + dy, i.z() + dz);
        if (!g.free(n)) continue;
        const double d = (g.at(n) - p).norm();
        if (d < best_d && c.flight_clear(p, g.at(n), hovers)) best = n, best_d = d;
      }
  return best;
}

std::optional<Path> lattice_path(const StaticClearance& c, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const std::vector<Hover>& hovers, const Box& room, const PathSearchOptions& opt) {
  Lattice g(room, opt.lattice, opt.max_lattice_nodes);
  g.block(c, hovers);
  const long from = attach(g, c, a, hovers), to = attach(g, c, b, hovers);
  if (from < 0 || to < 0) return std::nullopt;
  const MotionLimits& l = c.profile().limits();
  const double w = std::max(1.0, l.v_horizontal / std::max(l.v_vertical, 1e-9));
  std::vector<double> cost(g.count(), 1e300);
  std::vector<long> parent(g.count(), -1);
  using Item = std::pair<double, long>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const Eigen::Vector3d goal = g.at(to);
  cost[from] = 0.0;
  open.emplace(step_cost(goal - g.at(from), w), from);
  while (!open.empty()) {
    const auto [f, n] = open.top();
    open.pop();
    if (n == to) break;
    const Eigen::Vector3d p = g.at(n);
    if (f - step_cost(goal - p, w) > cost[n] + 1e-12) continue;  // stale entry
    const Index3 i = g.index_of(p);
    for (long dz = -1; dz <= 1; ++dz)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dx = -1; dx <= 1; ++dx) {
          const long m = g.id(i.x() + dx, i.y() + dy, i.z() + dz);
          if (m == n || !g.free(m)) continue;
          const double c2 = cost[n] + step_cost(g.at(m) - p, w);
          if (c2 < cost[m]) {
            cost[m] = c2;
            parent[m] = n;
            open.emplace(c2 + step_cost(goal - g.at(m), w), m);
          }
        }
  }
  if (parent[to] < 0 && to != from) return std::nullopt;
  Path nodes{b};
  for (long n = to; n >= 0; n = parent[n]) nodes.push_back(g.at(n));
  nodes.push_back(a);
  std::reverse(nodes.begin(), nodes.end());
  // Shorten: from each kept waypoint fly as far along the lattice path as stays clear.
  Path out{a};
  std::size_t i = 0;
  while (i + 1 < nodes.size()) {
    std::size_t j = i + 1;
    if (!c.flight_clear(nodes[i], nodes[j], hovers)) return std::nullopt;
    for (std::size_t step = 1; j + step < nodes.size() && c.flight_clear(nodes[i], nodes[j + step], hovers); step *= 2)
      j += step;
    for (std::size_t step = (j - i) / 2; step >= 1; step /= 2)
      if (j + step < nodes.size() && c.flight_clear(nodes[i], nodes[j + step], hovers)) j += step;
    out.push_back(nodes[j]);
    i = j;
  }
  if (static_cast<int>(out.size()) - 1 > opt.max_segments) return std::nullopt;
  return out;
}

}  // namespace

std::optional<std::vector<Eigen::Vector3d>> find_path(const StaticClearance& clearance, const Eigen::Vector3d& a,
                                                      const Eigen::Vector3d& b, const std::vector<Hover>& hovers,
                                                      const Box& room, const PathSearchOptions& options) {
  if (clearance.flight_clear(a, b, hovers)) return Path{a, b};
  for (const Path& p : standard_detours(a, b, clearance.profile().limits()))
    if (path_clear(clearance, p, hovers, room)) return p;
  if (!options.lattice_search) return std::nullopt;
  return lattice_path(clearance, a, b, hovers, room, options);
}

}  // namespace windres
