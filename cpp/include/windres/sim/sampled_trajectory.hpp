#pragma once
// A trajectory given as uniformly spaced position samples (replayed flight logs, another
// planner's output, the predictor's training references). Positions are interpolated linearly;
// velocity and acceleration come from finite differences of the samples (central inside, one-sided
// at the ends), interpolated the same way. Before the first and after the last sample the
// trajectory holds its end position at rest.
#include <Eigen/Core>
#include <vector>

namespace windres::sim {

class SampledTrajectory {
 public:
  SampledTrajectory() = default;
  // samples: positions at t0, t0 + dt, ...; velocities optional (same length) else differenced.
  SampledTrajectory(double t0, double dt, std::vector<Eigen::Vector3d> positions,
                    std::vector<Eigen::Vector3d> velocities = {});

  bool empty() const { return positions_.empty(); }
  double start_time() const { return t0_; }
  double end_time() const { return t0_ + dt_ * (positions_.empty() ? 0 : positions_.size() - 1); }
  double dt() const { return dt_; }
  size_t size() const { return positions_.size(); }
  Eigen::Vector3d position(double t) const;
  Eigen::Vector3d velocity(double t) const;
  Eigen::Vector3d acceleration(double t) const;
  // Position, velocity and acceleration at t in one lookup (the simulator's inner loop).
  void sample(double t, Eigen::Vector3d& p, Eigen::Vector3d& v, Eigen::Vector3d& a) const {
    const double u = (t - t0_) / dt_;
    const size_t n = positions_.size();
    if (u <= 0.0 || n == 1 || u >= static_cast<double>(n - 1)) {
      p = position(t);
      v = velocity(t);
      a = acceleration(t);
      return;
    }
    const size_t k = static_cast<size_t>(u);
    const double f = u - static_cast<double>(k);
    p = positions_[k] + f * (positions_[k + 1] - positions_[k]);
    v = velocities_[k] + f * (velocities_[k + 1] - velocities_[k]);
    a = accelerations_[k] + f * (accelerations_[k + 1] - accelerations_[k]);
  }

 private:
  Eigen::Vector3d interpolate(const std::vector<Eigen::Vector3d>& s, double t, bool hold_value) const;
  double t0_ = 0.0, dt_ = 1.0;
  std::vector<Eigen::Vector3d> positions_, velocities_, accelerations_;
};

}  // namespace windres::sim
