#include "windres/sim/neighbor_grid.hpp"

#include <limits>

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
  std::vector<int>& fill = cell_of_;  // reuse: becomes the write cursor per drone's cell
  std::vector<int> cursor(start_.begin(), start_.end() - 1);
  for (int i = 0; i < n; ++i) items_[cursor[fill[i]]++] = i;
}

}  // namespace windres::sim
