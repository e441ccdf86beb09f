#include "windres/motion/straight_line_motion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace windres {

double StraightLineMotion::line_limit(const Eigen::Vector3d& u, double horizontal, double vertical) {
  const double h = std::hypot(u.x(), u.y());
  const double v = std::abs(u.z());
  double cap = std::numeric_limits<double>::infinity();
  if (h > 1e-12) cap = std::min(cap, horizontal / h);
  if (v > 1e-12) cap = std::min(cap, vertical / v);
  return std::isfinite(cap) ? cap : std::min(horizontal, vertical);
}

StraightLineMotion::StraightLineMotion(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                                       const MotionLimits& limits)
    : start_(start), goal_(goal) {
  if (!start.allFinite() || !goal.allFinite())
    throw std::invalid_argument("straight-line motion: start and goal must be finite");
  limits.check();
  const Eigen::Vector3d d = goal - start;
  const double length = d.norm();
  if (length > 0.0) direction_ = d / length;
  const double v = line_limit(direction_, limits.v_horizontal, limits.v_vertical);
  const double a = line_limit(direction_, limits.a_horizontal, limits.a_vertical);
  profile_ = TrapezoidalProfile(length, v, a);
}

Eigen::Vector3d StraightLineMotion::position(double t) const { return start_ + direction_ * profile_.at(t).s; }

Eigen::Vector3d StraightLineMotion::velocity(double t) const { return direction_ * profile_.at(t).v; }

PolynomialTrajectory StraightLineMotion::to_polynomial() const {
  std::vector<PolynomialPiece> pieces;
  if (profile_.duration() <= 0.0) return PolynomialTrajectory({}, start_);
  // Each phase is exactly quadratic in local time: s(tau) = s0 + v0 tau + a/2 tau^2.
  auto add = [&](double t0, double duration) {
    if (duration <= 0.0) return;
    const PathState st = profile_.at(t0);
    const double accel = profile_.at(t0 + 0.5 * duration).a;
    PolynomialPiece p;
    p.duration = duration;
    const Eigen::Vector3d p0 = start_ + direction_ * st.s;
    p.coeffs.block<3, 1>(0, 0) = p0;
    p.coeffs.block<3, 1>(0, 1) = direction_ * st.v;
    p.coeffs.block<3, 1>(0, 2) = direction_ * (0.5 * accel);
    pieces.push_back(p);
  };
  const double ta = profile_.accel_time(), tc = profile_.cruise_time();
  add(0.0, ta);
  add(ta, tc);
  add(ta + tc, profile_.duration() - ta - tc);
  return PolynomialTrajectory(std::move(pieces), start_);
}

}  // namespace windres
