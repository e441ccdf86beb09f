#pragma once
// Uniform grid of vertical columns over the drones' horizontal positions, rebuilt every step by a
// counting sort (O(n + cells)). Downwash acts mostly vertically and reaches far below a drone but
// only a short distance sideways, so a column grid finds every drone in a jet's box by visiting a
// few columns instead of all pairs (the standard "cell list" of particle simulations).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace windres::sim {

class ColumnGrid {
 public:
  // Cells at least `min_cell` wide; widened if needed so that there are at most ~4n + 64 cells.
  void build(const std::vector<Eigen::Vector3d>& positions, double min_cell);

  double cell() const { return cell_; }
  // Calls f(i) for every drone i inside [xlo, xhi] x [ylo, yhi] x [zlo, zhi] (positions as of the
  // last build). Within a column drones are sorted by height, so the height window costs a search.
  template <class F>
  void for_each_in_box(double xlo, double xhi, double ylo, double yhi, double zlo, double zhi, F&& f) const {
    if (nx_ == 0) return;
    const int ix0 = std::max(0, cell_index(xlo, x0_)), ix1 = std::min(nx_ - 1, cell_index(xhi, x0_));
    const int iy0 = std::max(0, cell_index(ylo, y0_)), iy1 = std::min(ny_ - 1, cell_index(yhi, y0_));
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) {
        const int c = iy * nx_ + ix;
        const int e = start_[c + 1];
        for (int k = lower(start_[c], e, zlo); k < e && zs_[k] <= zhi; ++k)
          if (xs_[k] >= xlo && xs_[k] <= xhi && ys_[k] >= ylo && ys_[k] <= yhi) f(items_[k]);
      }
  }
  template <class F>
  void for_each_in_box(double xlo, double xhi, double ylo, double yhi, F&& f) const {
    for_each_in_box(xlo, xhi, ylo, yhi, -std::numeric_limits<double>::infinity(),
                    std::numeric_limits<double>::infinity(), f);
  }
  // Calls f(i, j), i < j, exactly for the pairs whose coordinate differences are all <= r
  // (r <= cell()): each unordered pair once (half-shell of columns), for the pairs whose home
  // column (the lower one in the half-shell order) lies in [cbeg, cend).
  template <class F>
  void for_each_close_pair(double r, int cbeg, int cend, F&& f) const {
    static constexpr int kShell[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    for (int c = std::max(0, cbeg); c < std::min(cend, cells()); ++c) {
      const int iy = c / nx_, ix = c - iy * nx_;
      const int b = start_[c], e = start_[c + 1];
      if (b == e) continue;
      for (int k = b; k < e; ++k)
        for (int l = k + 1; l < e && zs_[l] - zs_[k] <= r; ++l)
          if (std::abs(xs_[l] - xs_[k]) <= r && std::abs(ys_[l] - ys_[k]) <= r) emit(items_[k], items_[l], f);
      for (const auto& o : kShell) {
        const int jx = ix + o[0], jy = iy + o[1];
        if (jx < 0 || jx >= nx_ || jy >= ny_) continue;
        const int d = jy * nx_ + jx;
        const int db = start_[d], de = start_[d + 1];
        if (db == de) continue;
        int lo = db;
        for (int k = b; k < e; ++k) {
          while (lo < de && zs_[lo] < zs_[k] - r) ++lo;
          for (int l = lo; l < de && zs_[l] <= zs_[k] + r; ++l)
            if (std::abs(xs_[l] - xs_[k]) <= r && std::abs(ys_[l] - ys_[k]) <= r) emit(items_[k], items_[l], f);
        }
      }
    }
  }

  int cells() const { return nx_ * ny_; }
  // Cell bounds b[0] = 0 <= b[1] <= ... <= b[parts] = cells() cutting the drones into `parts`
  // runs of consecutive cells with about n / parts drones each.
  void split(int parts, std::vector<int>& bounds) const;
  // The slots of cells [cbeg, cend) are begin(cbeg) .. begin(cend) - 1; slot k holds drone items()[k].
  int begin(int c) const { return start_[c]; }
  const std::vector<int>& items() const { return items_; }

 private:
  int cell_index(double v, double origin) const {
    const double x = (v - origin) * inv_cell_;
    if (!(x > -1e9)) return -1;  // also NaN
    if (x > 1e9) return 1 << 30;
    const int i = static_cast<int>(x);  // floor without a libm call (baseline x86-64 has no roundsd)
    return x < static_cast<double>(i) ? i - 1 : i;
  }
  int lower(int b, int e, double z) const {
    if (e - b <= 24) {
      while (b < e && zs_[b] < z) ++b;
      return b;
    }
    return static_cast<int>(std::lower_bound(zs_.begin() + b, zs_.begin() + e, z) - zs_.begin());
  }
  template <class F>
  static void emit(int a, int b, F& f) {
    if (a < b) f(a, b);
    else f(b, a);
  }
  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0, inv_cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<int> start_, items_, cell_of_, cursor_;
  std::vector<double> xs_, ys_, zs_;  // coordinates of items_, column by column
};

}  // namespace windres::sim
