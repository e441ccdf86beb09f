#include "windres/sim/pair_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace windres::sim {

namespace {
std::uint64_t pair_key(int i, int j) { return (static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint32_t>(j); }

inline void visit(const StepSettings& s, const std::vector<Eigen::Vector3d>& q, int i, int j,
                  std::vector<ClosePair>& out) {
  const Eigen::Vector3d d = q[j] - q[i];
  const double dist2 = d.squaredNorm();
  if (dist2 >= s.sep_r * s.sep_r) return;
  const bool collide = d.x() * d.x() + d.y() * d.y() < s.collide_r * s.collide_r && std::abs(d.z()) < s.collide_h;
  out.push_back(ClosePair{i, j, std::sqrt(dist2), collide});
}
}  // namespace

void collect_listed_pairs(const StepSettings& s, const std::vector<Eigen::Vector3d>& q, const NearPairs& near,
                          double cut, std::vector<ClosePair>& out) {
  for (std::size_t k = 0; k < near.live; ++k) {
    const NearPair& np = near.pairs[k];
    if (!(np.built_distance > cut)) visit(s, q, np.i, np.j, out);
  }
}

void collect_pair_rows(const StepSettings& s, const std::vector<Eigen::Vector3d>& q, int row_begin, int row_end,
                       std::vector<ClosePair>& out) {
  for (int i = row_begin; i < row_end; ++i)
    for (int j = i + 1; j < s.n; ++j) visit(s, q, i, j, out);
}

std::vector<int> triangle_rows(int n, int parts) {
  std::vector<int> rows(parts + 1, 0);
  for (int m = 0; m <= parts; ++m) {
    const double share = static_cast<double>(m) / parts;
    // Rows [0, r) of the triangle hold r (2n - r - 1) / 2 pairs: r for about that share of them.
    const double half = n - 0.5;
    rows[m] = m == parts ? n : static_cast<int>(std::lround(half - std::sqrt(half * half * (1.0 - share))));
    rows[m] = std::clamp(rows[m], m == 0 ? 0 : rows[m - 1], n);
  }
  return rows;
}

void PairBook::book(const std::vector<ClosePair>& close, double t, long step, RunResult& res) {
  for (const ClosePair& c : close) {
    if (c.dist < res.min_separation ||
        (c.dist == res.min_separation && res.min_separation_time == t &&
         (c.i < res.min_separation_i || (c.i == res.min_separation_i && c.j < res.min_separation_j)))) {
      res.min_separation = c.dist;
      res.min_separation_i = c.i;
      res.min_separation_j = c.j;
      res.min_separation_time = t;
    }
    if (!c.collide) continue;
    const auto key = pair_key(c.i, c.j);
    auto it = open_.find(key);
    if (it == open_.end()) {
      res.collisions.push_back(Collision{c.i, c.j, t, t, c.dist});
      open_.emplace(key, OpenCollision{static_cast<int>(res.collisions.size()) - 1, step});
    } else {
      Collision& col = res.collisions[it->second.index];
      col.t_end = t;
      col.min_distance = std::min(col.min_distance, c.dist);
      it->second.last_step = step;
    }
  }
}

void PairBook::close_step(long step) {
  for (auto it = open_.begin(); it != open_.end();) it = it->second.last_step != step ? open_.erase(it) : std::next(it);
}

void PairBook::sort_collisions(RunResult& res) {
  std::sort(res.collisions.begin(), res.collisions.end(), [](const Collision& a, const Collision& b) {
    return a.t_begin != b.t_begin ? a.t_begin < b.t_begin : (a.i != b.i ? a.i < b.i : a.j < b.j);
  });
}

}  // namespace windres::sim
