#include "windres/schedule/static_clearance.hpp"

#include <algorithm>
#include <cmath>

namespace windres {

StaticClearance::StaticClearance(const DroneProfile& profile, double interval, double step)
    : profile_(profile), check_(profile, interval, step) {
  // The widest the wind shape gets (at the top speed of the limits) and the longest stop.
  const MotionLimits& l = profile.limits();
  const double v_top = std::hypot(l.v_horizontal, l.v_vertical);
  const double k = profile.wind_scale(v_top) * 1.02;
  const VerticalSolid& wind = profile.hover_wind_shape();
  const VerticalSolid& safety = profile.safety_shape();
  const double stop = std::max({profile.stopping_distance(v_top, 0.0), profile.stopping_distance(v_top, -M_PI / 2),
                                profile.stopping_distance(v_top, M_PI / 2)});
  reach_xy_ = stop + safety.max_radius() * 1.02 + std::max(safety.max_radius(), wind.max_radius() * k) * 1.02;
  // Vertically, either drone's wind may reach the other: one bound for above and below.
  reach_z_ = stop + (wind.z_max() - wind.z_min()) * k + safety.z_max() - safety.z_min();
  hover_reach_xy_ = (safety.max_radius() + std::max(safety.max_radius(), wind.max_radius())) * 1.02;
  hover_reach_z_ = wind.z_max() - wind.z_min() + safety.z_max() - safety.z_min();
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

}  // namespace windres
