#include "windres/sim/sampled_trajectory.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace windres::sim {

SampledTrajectory::SampledTrajectory(double t0, double dt, const std::vector<Eigen::Vector3d>& positions,
                                     const std::vector<Eigen::Vector3d>& velocities)
    : t0_(t0), dt_(dt), count_(positions.size()) {
  if (!(dt > 0.0) || !std::isfinite(dt) || !std::isfinite(t0))
    throw std::invalid_argument("sampled trajectory: dt must be finite and > 0, got " + std::to_string(dt));
  if (positions.empty()) throw std::invalid_argument("sampled trajectory: no samples");
  if (!velocities.empty() && velocities.size() != positions.size())
    throw std::invalid_argument("sampled trajectory: " + std::to_string(velocities.size()) + " velocities for " +
                                std::to_string(positions.size()) + " positions");
  inv_dt_ = 1.0 / dt_;
  const size_t n = count_;
  packed_.assign(9 * n, 0.0);
  for (size_t k = 0; k < n; ++k) {
    if (!positions[k].allFinite())
      throw std::invalid_argument("sampled trajectory: sample " + std::to_string(k) + " is not finite");
    for (int a = 0; a < 3; ++a) packed_[9 * k + a] = positions[k][a];
  }
  // Finite differences: central inside, one-sided at the ends (offset `from` -> `to`).
  auto difference = [&](int from, int to) {
    if (n < 2) return;
    for (size_t k = 0; k < n; ++k) {
      const size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 == n ? n - 1 : k + 1;
      for (int a = 0; a < 3; ++a)
        packed_[9 * k + to + a] =
            (packed_[9 * hi + from + a] - packed_[9 * lo + from + a]) / (dt_ * static_cast<double>(hi - lo));
    }
  };
  if (velocities.empty()) {
    difference(0, 3);
  } else {
    for (size_t k = 0; k < n; ++k)
      for (int a = 0; a < 3; ++a) packed_[9 * k + 3 + a] = velocities[k][a];
  }
  difference(3, 6);
}

Eigen::Vector3d SampledTrajectory::component(double t, int offset, bool hold) const {
  const double u = (t - t0_) * inv_dt_;
  const size_t n = count_;
  auto at = [&](size_t k) {
    return Eigen::Vector3d(packed_[9 * k + offset], packed_[9 * k + offset + 1], packed_[9 * k + offset + 2]);
  };
  if (u <= 0.0) return hold ? at(0) : Eigen::Vector3d::Zero().eval();
  if (n == 1 || u >= static_cast<double>(n - 1)) return hold ? at(n - 1) : Eigen::Vector3d::Zero().eval();
  const size_t k = static_cast<size_t>(u);
  const double f = u - static_cast<double>(k);
  return (1.0 - f) * at(k) + f * at(k + 1);
}

}  // namespace windres::sim
