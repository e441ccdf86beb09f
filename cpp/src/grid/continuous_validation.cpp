#include "windres/grid/continuous_validation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>

#include "windres/parallel.hpp"

namespace windres {

namespace {

using FirstClashes = std::map<std::tuple<int, int, bool>, Violation>;

// The clashes at time t: each drone's buffers there, then every pair whose boxes overlap in x
// (a sweep over the boxes sorted by their low x).
void check_instant(const DroneProfile& profile, const std::vector<PolynomialTrajectory>& trajectories,
                   const std::vector<double>& start_times, double t, bool need_wind, FirstClashes& first) {
  const std::size_t n = trajectories.size();
  std::vector<BufferShape> safety, wind;
  std::vector<Eigen::Vector3d> pos(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double tau = t - start_times[i];
    pos[i] = trajectories[i].position(std::max(tau, 0.0));
    const Eigen::Vector3d v = tau < 0.0 ? Eigen::Vector3d::Zero() : trajectories[i].velocity(tau);
    safety.push_back(BufferShape::safety(profile, pos[i], v));
    if (need_wind) wind.push_back(BufferShape::wind(profile, pos[i], v));
  }
  auto note = [&](int a, int b, bool in_wind, const Eigen::Vector3d& place) {
    first.try_emplace({a, b, in_wind}, Violation{a, b, t, place, in_wind});
  };
  const auto& boxes = need_wind ? wind : safety;
  auto lo = [&](int i) { return std::min(boxes[i].bounds().min().x(), safety[i].bounds().min().x()); };
  auto hi = [&](int i) { return std::max(boxes[i].bounds().max().x(), safety[i].bounds().max().x()); };
  std::vector<int> by_x(n);
  std::iota(by_x.begin(), by_x.end(), 0);
  std::sort(by_x.begin(), by_x.end(), [&](int a, int b) { return lo(a) < lo(b); });
  for (std::size_t a = 0; a < n; ++a) {
    const int i = by_x[a];
    for (std::size_t b = a + 1; b < n && lo(by_x[b]) <= hi(i); ++b) {
      const int j = by_x[b];
      if (safety[i].overlaps(safety[j])) note(std::min(i, j), std::max(i, j), false, 0.5 * (pos[i] + pos[j]));
      if (need_wind) {
        if (safety[i].overlaps(wind[j])) note(i, j, true, pos[i]);
        if (safety[j].overlaps(wind[i])) note(j, i, true, pos[j]);
      }
    }
  }
}

}  // namespace

ValidationReport validate_continuous(const DroneProfile& profile, const std::vector<PolynomialTrajectory>& trajectories,
                                     const std::vector<double>& start_times, double sample_dt, Compatibility mode,
                                     bool report_wind_entries, int threads) {
  const std::size_t n = trajectories.size();
  if (start_times.size() != n)
    throw std::invalid_argument("validate: " + std::to_string(start_times.size()) + " start times for " +
                                std::to_string(n) + " drones");
  if (!(sample_dt > 0.0) || !std::isfinite(sample_dt))
    throw std::invalid_argument("validate: sample_dt must be positive");
  double end = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(start_times[i] >= 0.0) || !std::isfinite(start_times[i]))
      throw std::invalid_argument("validate: drone " + std::to_string(i) + " has start time " +
                                  std::to_string(start_times[i]));
    end = std::max(end, start_times[i] + trajectories[i].duration());
  }
  const bool need_wind = mode == Compatibility::Full || report_wind_entries;
  // Instants k * sample_dt before the end, and the end itself.
  const long instants = static_cast<long>(std::ceil(end / sample_dt)) + 1;
  // Consecutive instants per chunk, each chunk with its own first clashes, merged in time order:
  // the report does not depend on the number of threads.
  const long per_chunk = std::max(1L, instants / 64);
  const std::size_t chunks = static_cast<std::size_t>((instants + per_chunk - 1) / per_chunk);
  std::vector<FirstClashes> found(chunks);
  parallel_for(chunks, threads, [&](std::size_t c) {
    const long last = std::min(instants, static_cast<long>(c + 1) * per_chunk);
    for (long k = static_cast<long>(c) * per_chunk; k < last; ++k)
      check_instant(profile, trajectories, start_times, std::min(k * sample_dt, end), need_wind, found[c]);
  });
  FirstClashes first;
  for (const auto& chunk : found)
    for (const auto& [key, v] : chunk) first.try_emplace(key, v);
  ValidationReport report;
  report.mode = mode;
  for (const auto& [key, v] : first) add_clash(report, v);
  finish_report(report);
  return report;
}

}  // namespace windres
