#include "windres/grid/continuous_validation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>

namespace windres {

ValidationReport validate_continuous(const DroneProfile& profile, const std::vector<PolynomialTrajectory>& trajectories,
                                     const std::vector<double>& start_times, double sample_dt, Compatibility mode,
                                     bool report_wind_entries) {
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
  ValidationReport report;
  report.mode = mode;
  std::map<std::tuple<int, int, bool>, Violation> first;
  auto note = [&](int a, int b, bool wind, double t, const Eigen::Vector3d& place) {
    first.try_emplace({a, b, wind}, Violation{a, b, t, place, wind});
  };

  std::vector<BufferShape> safety, wind;
  std::vector<int> by_x(n);
  const long samples = static_cast<long>(std::ceil(end / sample_dt)) + 1;
  for (long k = 0; k <= samples; ++k) {
    const double t = std::min(k * sample_dt, end);
    safety.clear();
    wind.clear();
    std::vector<Eigen::Vector3d> pos(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double tau = t - start_times[i];
      pos[i] = trajectories[i].position(std::max(tau, 0.0));
      const Eigen::Vector3d v = tau < 0.0 ? Eigen::Vector3d::Zero() : trajectories[i].velocity(tau);
      safety.push_back(BufferShape::safety(profile, pos[i], v));
      if (need_wind) wind.push_back(BufferShape::wind(profile, pos[i], v));
    }
    // Sweep over x of the bounding boxes: only pairs whose boxes overlap in x are tested.
    const auto& boxes = need_wind ? wind : safety;
    auto lo = [&](int i) { return std::min(boxes[i].bounds().min().x(), safety[i].bounds().min().x()); };
    auto hi = [&](int i) { return std::max(boxes[i].bounds().max().x(), safety[i].bounds().max().x()); };
    std::iota(by_x.begin(), by_x.end(), 0);
    std::sort(by_x.begin(), by_x.end(), [&](int a, int b) { return lo(a) < lo(b); });
    for (std::size_t a = 0; a < n; ++a) {
      const int i = by_x[a];
      for (std::size_t b = a + 1; b < n && lo(by_x[b]) <= hi(i); ++b) {
        const int j = by_x[b];
        if (safety[i].overlaps(safety[j])) note(std::min(i, j), std::max(i, j), false, t, 0.5 * (pos[i] + pos[j]));
        if (need_wind) {
          if (safety[i].overlaps(wind[j])) note(i, j, true, t, pos[i]);
          if (safety[j].overlaps(wind[i])) note(j, i, true, t, pos[j]);
        }
      }
    }
    if (t >= end) break;
  }
  for (const auto& [key, v] : first) add_clash(report, v);
  finish_report(report);
  return report;
}

}  // namespace windres
