#include "windres/motion/waypoint_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace windres {

WaypointPath::WaypointPath(const std::vector<Eigen::Vector3d>& waypoints, const MotionLimits& limits,
                           const std::vector<double>& holds)
    : waypoints_(waypoints), holds_(holds) {
  if (waypoints.size() < 2) throw std::invalid_argument("waypoint path: needs at least a start and a goal");
  if (holds_.empty()) holds_.assign(waypoints.size(), 0.0);
  if (holds_.size() != waypoints.size())
    throw std::invalid_argument("waypoint path: " + std::to_string(holds.size()) + " holds for " +
                                std::to_string(waypoints.size()) + " waypoints");
  holds_.front() = holds_.back() = 0.0;
  for (std::size_t k = 0; k < waypoints.size(); ++k) {
    if (!waypoints[k].allFinite())
      throw std::invalid_argument("waypoint path: waypoint " + std::to_string(k) + " is not finite");
    if (!(holds_[k] >= 0.0) || !std::isfinite(holds_[k]))
      throw std::invalid_argument("waypoint path: hold " + std::to_string(k) + " must be finite and >= 0");
  }
  for (std::size_t k = 0; k + 1 < waypoints.size(); ++k) {
    segments_.emplace_back(waypoints[k], waypoints[k + 1], limits);
    duration_ += holds_[k] + segments_.back().duration();
  }
}

WaypointPath WaypointPath::step_aligned(const std::vector<Eigen::Vector3d>& waypoints, const MotionLimits& limits,
                                        double step) {
  if (!(step > 0.0)) throw std::invalid_argument("waypoint path: step must be positive");
  std::vector<double> holds(waypoints.size(), 0.0);
  double t = 0.0;
  for (std::size_t k = 0; k + 1 < waypoints.size(); ++k) {
    const double leave = std::ceil(t / step - 1e-9) * step;
    holds[k] = k == 0 ? 0.0 : std::max(0.0, leave - t);
    t = leave + StraightLineMotion(waypoints[k], waypoints[k + 1], limits).duration();
  }
  return WaypointPath(waypoints, limits, holds);
}

double WaypointPath::segment_start(std::size_t k) const {
  double t = 0.0;
  for (std::size_t i = 0; i < k; ++i) t += holds_[i] + segments_[i].duration();
  return t + holds_.at(k);
}

bool WaypointPath::aligned_to(double step) const {
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    const double q = segment_start(k) / step;
    if (std::abs(q - std::round(q)) > 1e-6) return false;
  }
  return true;
}

Eigen::Vector3d WaypointPath::position(double t) const {
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    if (t < holds_[k]) return waypoints_[k];
    t -= holds_[k];
    if (t < segments_[k].duration()) return segments_[k].position(t);
    t -= segments_[k].duration();
  }
  return waypoints_.back();
}

std::vector<Eigen::Vector3d> WaypointPath::samples(double dt) const {
  if (!(dt > 0.0)) throw std::invalid_argument("waypoint path: sample period must be positive");
  const long n = std::max(1L, static_cast<long>(std::ceil(duration_ / dt - 1e-9)));
  std::vector<Eigen::Vector3d> out;
  out.reserve(n + 1);
  for (long k = 0; k <= n; ++k) out.push_back(position(k * dt));
  return out;
}

PolynomialTrajectory WaypointPath::to_polynomial() const {
  std::vector<PolynomialPiece> pieces;
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    if (holds_[k] > 0.0) {
      PolynomialPiece hover;
      hover.duration = holds_[k];
      hover.coeffs.block<3, 1>(0, 0) = waypoints_[k];
      pieces.push_back(hover);
    }
    const PolynomialTrajectory segment = segments_[k].to_polynomial();
    pieces.insert(pieces.end(), segment.pieces().begin(), segment.pieces().end());
  }
  return PolynomialTrajectory(std::move(pieces), waypoints_.front());
}

}  // namespace windres
