#include "windres/sim/neighbor_grid.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace windres::sim {

void ColumnGrid::build(const std::vector<Eigen::Vector3d>& positions, double min_cell) {
  const int n = static_cast<int>(positions.size());
  if (n == 0) {
    nx_ = ny_ = 0;
    return;
  }
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  for (const auto& p : positions) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  cell_ = std::max(min_cell, 1e-6);
  const double max_cells = 4.0 * n + 64.0;
  while (true) {
    const double cx = std::floor((xmax - xmin) / cell_) + 1.0, cy = std::floor((ymax - ymin) / cell_) + 1.0;
    if (cx * cy <= max_cells) break;
    cell_ *= 1.5;
  }
  inv_cell_ = 1.0 / cell_;
  x0_ = xmin;
  y0_ = ymin;
  nx_ = static_cast<int>(std::floor((xmax - xmin) / cell_)) + 1;
  ny_ = static_cast<int>(std::floor((ymax - ymin) / cell_)) + 1;
  start_.assign(static_cast<size_t>(nx_) * ny_ + 1, 0);
  cell_of_.resize(n);
  for (int i = 0; i < n; ++i) {
    const int ix = std::min(nx_ - 1, cell_index(positions[i].x(), x0_));
    const int iy = std::min(ny_ - 1, cell_index(positions[i].y(), y0_));
    cell_of_[i] = iy * nx_ + ix;
    ++start_[cell_of_[i] + 1];
  }
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  items_.resize(n);
  cursor_.assign(start_.begin(), start_.end() - 1);
  for (int i = 0; i < n; ++i) items_[cursor_[cell_of_[i]]++] = i;
  // Sort every column by height (insertion sort: columns are short), ties by index.
  zs_.resize(n);
  for (int k = 0; k < n; ++k) zs_[k] = positions[items_[k]].z();
  const int cells = nx_ * ny_;
  for (int c = 0; c < cells; ++c) {
    const int b = start_[c], e = start_[c + 1];
    if (e - b > 32) {  // a tall column: sort properly
      std::vector<std::pair<double, int>> col;
      col.reserve(e - b);
      for (int k = b; k < e; ++k) col.emplace_back(zs_[k], items_[k]);
      std::sort(col.begin(), col.end());
      for (int k = b; k < e; ++k) {
        zs_[k] = col[k - b].first;
        items_[k] = col[k - b].second;
      }
      continue;
    }
    for (int k = b + 1; k < e; ++k) {
      const double z = zs_[k];
      const int it = items_[k];
      int m = k - 1;
      while (m >= b && (zs_[m] > z || (zs_[m] == z && items_[m] > it))) {
        zs_[m + 1] = zs_[m];
        items_[m + 1] = items_[m];
        --m;
      }
      zs_[m + 1] = z;
      items_[m + 1] = it;
    }
  }
  xs_.resize(n);
  ys_.resize(n);
  for (int k = 0; k < n; ++k) {
    xs_[k] = positions[items_[k]].x();
    ys_[k] = positions[items_[k]].y();
  }
}

void ColumnGrid::split(int parts, std::vector<int>& bounds) const {
  parts = std::max(1, parts);
  bounds.assign(parts + 1, cells());
  bounds[0] = 0;
  if (cells() == 0) return;
  const int n = static_cast<int>(items_.size());
  // First cell whose prefix count reaches the member's share (start_ is non-decreasing).
  for (int m = 1; m < parts; ++m) {
    const int target = static_cast<int>((static_cast<long>(n) * m + parts / 2) / parts);
    bounds[m] = static_cast<int>(std::lower_bound(start_.begin(), start_.end() - 1, target) - start_.begin());
    bounds[m] = std::max(bounds[m], bounds[m - 1]);
  }
}

}  // namespace windres::sim
