#include "windres/grid/grid_spec.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace windres {

namespace {
constexpr int kKeyOffset = 1 << 15;  // octomap tree_max_val for 16 levels
}

GridSpec::GridSpec(double cell_size, double step) : cell_(cell_size), dt_(step) {
  if (!(cell_size > 0.0) || !std::isfinite(cell_size))
    throw std::invalid_argument("grid: cell size must be positive, got " + std::to_string(cell_size));
  if (!(step > 0.0) || !std::isfinite(step))
    throw std::invalid_argument("grid: time step must be positive, got " + std::to_string(step));
}

octomap::OcTreeKey GridSpec::key_of(const Eigen::Vector3d& p) const {
  octomap::OcTreeKey k;
  for (int a = 0; a < 3; ++a) {
    const double idx = std::floor(p[a] / cell_) + kKeyOffset;
    if (!(idx >= 0.0 && idx < 2.0 * kKeyOffset))
      throw std::invalid_argument("grid: coordinate " + std::to_string(p[a]) +
                                  " m is outside the OctoMap key range at cell size " + std::to_string(cell_) + " m");
    k[a] = static_cast<octomap::key_type>(idx);
  }
  return k;
}

Eigen::Vector3d GridSpec::cell_min(const octomap::OcTreeKey& k) const {
  return Eigen::Vector3d((static_cast<int>(k[0]) - kKeyOffset) * cell_, (static_cast<int>(k[1]) - kKeyOffset) * cell_,
                         (static_cast<int>(k[2]) - kKeyOffset) * cell_);
}

Eigen::Vector3d GridSpec::cell_center(const octomap::OcTreeKey& k) const {
  return cell_min(k) + Eigen::Vector3d::Constant(0.5 * cell_);
}

std::int64_t GridSpec::step_floor(double t) const { return static_cast<std::int64_t>(std::floor(t / dt_ + 1e-9)); }
std::int64_t GridSpec::step_ceil(double t) const { return static_cast<std::int64_t>(std::ceil(t / dt_ - 1e-9)); }

}  // namespace windres
