#include "windres/geometry/stopping_distance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace windres {

namespace {
void check_increasing(const std::vector<double>& v, const char* what) {
  if (v.empty()) throw std::invalid_argument(std::string("stopping-distance table: no ") + what);
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]))
      throw std::invalid_argument(std::string("stopping-distance table: ") + what + " " + std::to_string(i) +
                                  " is not finite");
    if (i > 0 && !(v[i] > v[i - 1]))
      throw std::invalid_argument(std::string("stopping-distance table: ") + what +
                                  " must be strictly increasing (entry " + std::to_string(i) + ")");
  }
}

// Index i and weight w such that x lies between v[i] and v[i+1] (clamped at both ends).
std::pair<size_t, double> bracket(const std::vector<double>& v, double x) {
  if (v.size() == 1 || x <= v.front()) return {0, 0.0};
  if (x >= v.back()) return {v.size() - 2, 1.0};
  const size_t i = std::upper_bound(v.begin(), v.end(), x) - v.begin() - 1;
  return {i, (x - v[i]) / (v[i + 1] - v[i])};
}
}  // namespace

StoppingDistanceTable::StoppingDistanceTable(std::vector<double> speeds, std::vector<double> elevations,
                                             std::vector<std::vector<double>> distances)
    : speeds_(std::move(speeds)), elevations_(std::move(elevations)), distances_(std::move(distances)) {
  check_increasing(speeds_, "speeds");
  check_increasing(elevations_, "elevations");
  if (speeds_.front() < 0.0) throw std::invalid_argument("stopping-distance table: speeds must be >= 0");
  if (elevations_.front() < -std::numbers::pi / 2 - 1e-9 || elevations_.back() > std::numbers::pi / 2 + 1e-9)
    throw std::invalid_argument("stopping-distance table: elevations must lie in [-pi/2, pi/2] rad");
  if (distances_.size() != speeds_.size())
    throw std::invalid_argument("stopping-distance table: " + std::to_string(distances_.size()) +
                                " rows of distances for " + std::to_string(speeds_.size()) + " speeds");
  for (size_t i = 0; i < distances_.size(); ++i) {
    if (distances_[i].size() != elevations_.size())
      throw std::invalid_argument("stopping-distance table: row " + std::to_string(i) + " has " +
                                  std::to_string(distances_[i].size()) + " distances for " +
                                  std::to_string(elevations_.size()) + " elevations");
    for (size_t j = 0; j < elevations_.size(); ++j)
      if (!std::isfinite(distances_[i][j]) || distances_[i][j] < 0.0)
        throw std::invalid_argument("stopping-distance table: distance at row " + std::to_string(i) + ", column " +
                                    std::to_string(j) + " must be finite and >= 0");
  }
  envelope_ = distances_;
  for (size_t i = 1; i < envelope_.size(); ++i)
    for (size_t j = 0; j < elevations_.size(); ++j) envelope_[i][j] = std::max(envelope_[i][j], envelope_[i - 1][j]);
}

double StoppingDistanceTable::operator()(double speed, double elevation) const {
  if (speeds_.empty()) return 0.0;
  speed = std::max(0.0, speed);
  const auto [j, wj] = bracket(elevations_, elevation);
  auto row = [&](size_t i) {
    if (elevations_.size() == 1) return envelope_[i][0];
    return envelope_[i][j] * (1.0 - wj) + envelope_[i][j + 1] * wj;
  };
  if (speeds_.size() == 1) return row(0) * (speeds_[0] > 0.0 ? speed / speeds_[0] : 1.0);
  if (speed >= speeds_.back()) {
    // Beyond the measured range: extend with the last slope (never below the last value).
    const size_t n = speeds_.size();
    const double slope = std::max(0.0, (row(n - 1) - row(n - 2)) / (speeds_[n - 1] - speeds_[n - 2]));
    return row(n - 1) + slope * (speed - speeds_.back());
  }
  if (speed <= speeds_.front()) return row(0) * (speeds_.front() > 0.0 ? speed / speeds_.front() : 1.0);
  const auto [i, wi] = bracket(speeds_, speed);
  return row(i) * (1.0 - wi) + row(i + 1) * wi;
}

}  // namespace windres
