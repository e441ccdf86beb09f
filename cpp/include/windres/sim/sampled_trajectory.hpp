#pragma once
// A trajectory given as uniformly spaced position samples (replayed flight logs, another
// planner's output, the predictor's training references). Positions are interpolated linearly;
// velocity and acceleration come from finite differences of the samples (central inside, one-sided
// at the ends), interpolated the same way. Before the first and after the last sample the
// trajectory holds its end position at rest. Samples are stored interleaved (p, v, a: 9 doubles)
// so that one evaluation touches one place in memory.
#include <Eigen/Core>
#include <vector>

namespace windres::sim {

class SampledTrajectory {
 public:
  SampledTrajectory() = default;
  // samples: positions at t0, t0 + dt, ...; velocities optional (same length) else differenced.
  SampledTrajectory(double t0, double dt, const std::vector<Eigen::Vector3d>& positions,
                    const std::vector<Eigen::Vector3d>& velocities = {});

  bool empty() const { return count_ == 0; }
  double start_time() const { return t0_; }
  double end_time() const { return t0_ + dt_ * (count_ == 0 ? 0 : count_ - 1); }
  double dt() const { return dt_; }
  size_t size() const { return count_; }
  Eigen::Vector3d position(double t) const { return component(t, 0, true); }
  Eigen::Vector3d velocity(double t) const { return component(t, 3, false); }
  Eigen::Vector3d acceleration(double t) const { return component(t, 6, false); }

  // Position, velocity and acceleration at t in one lookup (the simulator's inner loop).
  void sample(double t, Eigen::Vector3d& p, Eigen::Vector3d& v, Eigen::Vector3d& a) const {
    const double u = (t - t0_) * inv_dt_;
    if (!(u > 0.0) || count_ == 1 || u >= static_cast<double>(count_ - 1)) {
      p = position(t);
      v = velocity(t);
      a = acceleration(t);
      return;
    }
    const size_t k = static_cast<size_t>(u);
    const double f = u - static_cast<double>(k), g = 1.0 - f;
    const double* x = packed_.data() + 9 * k;
    // The next step reads the sample after these two: fetch it now. A swarm's references are one
    // stream per drone, too many for the hardware prefetcher (perf: without this, the reference
    // follower waits on these loads for most of its time).
    if (k + 2 < count_) {
      __builtin_prefetch(x + 18);
      __builtin_prefetch(x + 26);
    }
    p = Eigen::Vector3d(g * x[0] + f * x[9], g * x[1] + f * x[10], g * x[2] + f * x[11]);
    v = Eigen::Vector3d(g * x[3] + f * x[12], g * x[4] + f * x[13], g * x[5] + f * x[14]);
    a = Eigen::Vector3d(g * x[6] + f * x[15], g * x[7] + f * x[16], g * x[8] + f * x[17]);
  }

 private:
  // offset 0: position (held at the ends), 3: velocity, 6: acceleration (zero outside).
  Eigen::Vector3d component(double t, int offset, bool hold) const;
  double t0_ = 0.0, dt_ = 1.0, inv_dt_ = 1.0;
  size_t count_ = 0;
  std::vector<double> packed_;
};

}  // namespace windres::sim
