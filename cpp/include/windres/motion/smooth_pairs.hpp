#pragma once
// The pair geometry of the smooth programme (python/windres/smooth_trajectories.py, docs/planner.md
// "Smooth trajectories"): how far one drone clears each other drone at every sample of one
// horizon, each pair as vertical cylinders around the two drones' stopping segments, and the rows
// (separating planes from the current iterate) that drone's programme keeps. The programme asks
// this once per drone solve and once per drone after every sweep; kept in the core for speed.
#include <cstdint>
#include <utility>
#include <vector>

namespace windres {

// A separation: one drone's centre stays out of a vertical cylinder of this radius and half
// height (m) around the other's, both growing linearly with a speed (m/s).
struct GrowingCylinder {
  double radius = 0.0;
  double half_height = 0.0;
  double radius_per_speed = 0.0;
  double half_height_per_speed = 0.0;
  double radius_at(double speed) const { return radius + radius_per_speed * speed; }
  double half_height_at(double speed) const { return half_height + half_height_per_speed * speed; }
};

struct SmoothPairSettings {
  GrowingCylinder partial;  // safety against safety (relaxed pairs, partial mode)
  GrowingCylinder full;     // safety against the wind buffer
  double level_band = 0.0;  // closer in height than this, either drone may be in the other's wind (m)
  double margin = 0.0;      // beyond the separation, at the samples (m)
  double near = 0.0;        // pairs closer than this beyond the margin get rows (m)
  double prune_slack = 0.0;  // pairs whose lower bound on the gap is this far beyond near are left out
  double accept = 0.0;       // share of its margin a pair must clear for the horizon to end
};

// The sampled trajectories of all drones: positions and velocities (samples, drones, 3) and
// stopping scales (samples, drones; the stopping point is p + kappa v), row-major.
struct SampledDrones {
  const double* positions;
  const double* velocities;
  const double* kappas;
  int samples;
  int drones;
};

// What one drone's programme keeps against the others: weights . (position + kappa velocity) >=
// low at sample `samples[r]`, weights (3 per row).
struct PairRows {
  std::vector<int> samples;
  std::vector<double> weights;
  std::vector<double> kappas;
  std::vector<double> lows;
};

class SmoothPairs {
 public:
  // Per pair and sample (drones, drones, samples, row-major): the caps on the radius and half
  // height (inf: none), the pair's margins along each, and whether it must keep both caps near
  // poses the cylinders do not clear; relaxed (drones, drones): the pair keeps the partial
  // separation.
  SmoothPairs(SmoothPairSettings settings, int drones, int samples, std::vector<double> cap_radius,
              std::vector<double> cap_half, std::vector<double> margin_radius, std::vector<double> margin_half,
              std::vector<std::uint8_t> both, std::vector<std::uint8_t> relaxed);

  // The drones that may come within `near` of drone i at some sample (a lower bound on each
  // pair's gap: the stopping segments' midpoints apart, less their half lengths and the largest
  // cylinder at the pair's speed).
  std::vector<int> near_drones(int i, const SampledDrones& at) const;
  // Drone i's gap (m; < 0: short) to each of `others` at every sample, (samples, others) row-major.
  std::vector<double> gaps(int i, const SampledDrones& at, const std::vector<int>& others) const;
  // Drone i's largest shortfalls: beyond clear, and beyond `accept` of the margin.
  std::pair<double, double> shortfalls(int i, const SampledDrones& at) const;
  // Every drone's shortfalls, (drones, 2) row-major, on `threads` threads.
  std::vector<double> all_shortfalls(const SampledDrones& at, int threads) const;
  // Drone i's rows against the drones near it.
  PairRows rows(int i, const SampledDrones& at) const;

  int drones() const { return n_; }
  int samples() const { return samples_; }

 private:
  struct Gap;
  Gap gap_at(int i, int j, int s, const SampledDrones& at) const;
  std::size_t pair_sample(int i, int j, int s) const { return (static_cast<std::size_t>(i) * n_ + j) * samples_ + s; }

  SmoothPairSettings settings_;
  int n_;
  int samples_;
  std::vector<double> cap_radius_, cap_half_, margin_radius_, margin_half_;
  std::vector<std::uint8_t> both_, relaxed_;
};

}  // namespace windres
