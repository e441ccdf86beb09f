#include "windres/schedule/static_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace windres {

StaticClearance::StaticClearance(const DroneProfile& profile, double interval, double step)
    : profile_(profile), check_(profile, interval, step) {
  const MotionLimits& l = profile.limits();
  std::tie(reach_xy_, reach_z_) = reach_at(std::hypot(l.v_horizontal, l.v_vertical));
  const VerticalSolid& wind = profile.hover_wind_shape();
  const VerticalSolid& safety = profile.safety_shape();
  hover_reach_xy_ = (safety.max_radius() + std::max(safety.max_radius(), wind.max_radius())) * 1.02;
  hover_reach_z_ = wind.z_max() - wind.z_min() + safety.z_max() - safety.z_min();
  double v_approach = 0.0;  // the fastest of the approach flights (rest to rest: the middle)
  for (const Eigen::Vector3d& u : approach_directions()) {
    const StraightLineMotion f(Eigen::Vector3d::Zero(), kApproach * u, l);
    v_approach = std::max(v_approach, f.velocity(0.5 * f.duration()).norm());
  }
  std::tie(approach_reach_xy_, approach_reach_z_) = reach_at(v_approach);
  approach_reach_xy_ += kApproach;
  approach_reach_z_ += kApproach;
}

std::pair<double, double> StaticClearance::reach_at(double v) const {
  // The widest the wind shape gets at speed v and the longest stop from it.
  const double k = profile_.wind_scale(v) * 1.02;
  const VerticalSolid& wind = profile_.hover_wind_shape();
  const VerticalSolid& safety = profile_.safety_shape();
  const double stop = std::max({profile_.stopping_distance(v, 0.0), profile_.stopping_distance(v, -M_PI / 2),
                                profile_.stopping_distance(v, M_PI / 2)});
  const double xy = stop + safety.max_radius() * 1.02 + std::max(safety.max_radius(), wind.max_radius() * k) * 1.02;
  // Vertically, either drone's wind may reach the other: one bound for above and below.
  const double z = stop + (wind.z_max() - wind.z_min()) * k + safety.z_max() - safety.z_min();
  return {xy, z};
}

std::vector<Eigen::Vector3d> StaticClearance::approach_directions() {
  std::vector<Eigen::Vector3d> directions;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) directions.push_back(Eigen::Vector3d(x, y, z).normalized());
  return directions;
}

bool StaticClearance::hover_clash(const Eigen::Vector3d& p, const Eigen::Vector3d& q, Compatibility mode) const {
  const double k = profile_.wind_scale(0.0);
  return check_.clash(IntervalTrack::Piece{p, p, k}, IntervalTrack::Piece{q, q, k}, mode);
}

bool StaticClearance::near(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& q) const {
  return q.x() >= lo.x() - reach_xy_ && q.x() <= hi.x() + reach_xy_ && q.y() >= lo.y() - reach_xy_ &&
         q.y() <= hi.y() + reach_xy_ && q.z() >= lo.z() - reach_z_ && q.z() <= hi.z() + reach_z_;
}

bool StaticClearance::flight_clash(const StraightLineMotion& flight, const Eigen::Vector3d& q,
                                   Compatibility mode) const {
  return !clear(flight, {Hover{q, mode}});
}

bool StaticClearance::flight_clear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   const std::vector<Hover>& hovers) const {
  return clear(StraightLineMotion(a, b, profile_.limits()), hovers);
}

bool StaticClearance::clear(const StraightLineMotion& flight, const std::vector<Hover>& hovers) const {
  const Eigen::Vector3d lo = flight.start().cwiseMin(flight.goal()), hi = flight.start().cwiseMax(flight.goal());
  std::vector<const Hover*> close;
  for (const Hover& h : hovers)
    if (near(lo, hi, h.at)) close.push_back(&h);
  if (close.empty()) return true;
  const IntervalTrack track(profile_, flight, check_.interval());
  for (long k = -1; k <= track.count(); ++k)
    for (const Hover* h : close)
      if (check_.clash(track.at(k), IntervalTrack::Piece{h->at, h->at, profile_.wind_scale(0.0)}, h->mode))
        return false;
  return true;
}

bool StaticClearance::pose_clear(const Eigen::Vector3d& p, const std::vector<Hover>& hovers) const {
  for (const Hover& h : hovers)
    if (near(p, p, h.at) && hover_clash(p, h.at, h.mode)) return false;
  return true;
}

bool StaticClearance::arrival_clear(const Eigen::Vector3d& p, const Eigen::Vector3d& q, Compatibility mode) const {
  return approach_clear(p, q, mode, true);
}

bool StaticClearance::departure_clear(const Eigen::Vector3d& p, const Eigen::Vector3d& q, Compatibility mode) const {
  return approach_clear(p, q, mode, false);
}

bool StaticClearance::approach_clear(const Eigen::Vector3d& p, const Eigen::Vector3d& q, Compatibility mode,
                                     bool arriving) const {
  const Hover other{q, mode};
  const Eigen::Vector3d gap = (q - p).cwiseAbs();
  if (std::hypot(gap.x(), gap.y()) > approach_reach_xy_ || gap.z() > approach_reach_z_) return true;
  // The directions away from q first: usually the first one is clear.
  std::vector<Eigen::Vector3d> directions = approach_directions();
  const Eigen::Vector3d away = (p - q).normalized();
  std::stable_sort(directions.begin(), directions.end(),
                   [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) { return u.dot(away) > v.dot(away); });
  for (const Eigen::Vector3d& u : directions) {
    const Eigen::Vector3d far = p + kApproach * u;
    if (arriving ? flight_clear(far, p, {other}) : flight_clear(p, far, {other})) return true;
  }
  return false;
}

}  // namespace windres
