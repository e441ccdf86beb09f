#pragma once
// Uniform grid of vertical columns over the drones' horizontal positions, rebuilt every step by a
// counting sort (O(n + cells)). Downwash acts mostly vertically and reaches far below a drone but
// only a short distance sideways, so a column grid finds every drone in a jet's box by visiting a
// few columns instead of all pairs (the standard "cell list" of particle simulations).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace windres::sim {

class ColumnGrid {
 public:
  // Cells at least `min_cell` wide; widened if needed so that there are at most ~4n + 64 cells.
  void build(const std::vector<Eigen::Vector3d>& positions, double min_cell);

  double cell() const { return cell_; }
  // Calls f(i) for every drone i in a column overlapping [xlo, xhi] x [ylo, yhi] (a superset of
  // the drones inside; the caller tests exactly). Columns are visited in a fixed order and drones
  // in a column in increasing index.
  template <class F>
  void for_each_in_box(double xlo, double xhi, double ylo, double yhi, F&& f) const {
    if (nx_ == 0) return;
    const int ix0 = std::max(0, cell_index(xlo, x0_)), ix1 = std::min(nx_ - 1, cell_index(xhi, x0_));
    const int iy0 = std::max(0, cell_index(ylo, y0_)), iy1 = std::min(ny_ - 1, cell_index(yhi, y0_));
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) {
        const int c = iy * nx_ + ix;
        for (int k = start_[c]; k < start_[c + 1]; ++k) f(items_[k]);
      }
  }

 private:
  int cell_index(double v, double origin) const { return static_cast<int>(std::floor((v - origin) / cell_)); }
  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<int> start_, items_, cell_of_;
};

}  // namespace windres::sim
