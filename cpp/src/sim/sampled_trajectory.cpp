#include "windres/sim/sampled_trajectory.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace windres::sim {

namespace {
std::vector<Eigen::Vector3d> difference(const std::vector<Eigen::Vector3d>& x, double dt) {
  const size_t n = x.size();
  std::vector<Eigen::Vector3d> d(n, Eigen::Vector3d::Zero());
  if (n < 2) return d;
  for (size_t k = 1; k + 1 < n; ++k) d[k] = (x[k + 1] - x[k - 1]) / (2.0 * dt);
  d[0] = (x[1] - x[0]) / dt;
  d[n - 1] = (x[n - 1] - x[n - 2]) / dt;
  return d;
}
}  // namespace

SampledTrajectory::SampledTrajectory(double t0, double dt, std::vector<Eigen::Vector3d> positions,
                                     std::vector<Eigen::Vector3d> velocities)
    : t0_(t0), dt_(dt), positions_(std::move(positions)), velocities_(std::move(velocities)) {
  if (!(dt > 0.0) || !std::isfinite(dt) || !std::isfinite(t0))
    throw std::invalid_argument("sampled trajectory: dt must be finite and > 0, got " + std::to_string(dt));
  if (positions_.empty()) throw std::invalid_argument("sampled trajectory: no samples");
  for (size_t k = 0; k < positions_.size(); ++k)
    if (!positions_[k].allFinite())
      throw std::invalid_argument("sampled trajectory: sample " + std::to_string(k) + " is not finite");
  if (velocities_.empty()) velocities_ = difference(positions_, dt_);
  if (velocities_.size() != positions_.size())
    throw std::invalid_argument("sampled trajectory: " + std::to_string(velocities_.size()) + " velocities for " +
                                std::to_string(positions_.size()) + " positions");
  accelerations_ = difference(velocities_, dt_);
}

Eigen::Vector3d SampledTrajectory::interpolate(const std::vector<Eigen::Vector3d>& s, double t, bool hold_value) const {
  const double u = (t - t0_) / dt_;
  const size_t n = s.size();
  if (u <= 0.0 || n == 1) return hold_value ? s.front() : (u <= 0.0 ? Eigen::Vector3d::Zero().eval() : s.front());
  if (u >= static_cast<double>(n - 1)) return hold_value ? s.back() : Eigen::Vector3d::Zero().eval();
  const size_t k = static_cast<size_t>(u);
  const double f = u - static_cast<double>(k);
  return (1.0 - f) * s[k] + f * s[k + 1];
}

Eigen::Vector3d SampledTrajectory::position(double t) const { return interpolate(positions_, t, true); }
Eigen::Vector3d SampledTrajectory::velocity(double t) const { return interpolate(velocities_, t, false); }
Eigen::Vector3d SampledTrajectory::acceleration(double t) const { return interpolate(accelerations_, t, false); }

}  // namespace windres::sim
