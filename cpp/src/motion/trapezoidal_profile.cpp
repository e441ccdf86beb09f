#include "windres/motion/trapezoidal_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace windres {

TrapezoidalProfile::TrapezoidalProfile(double length, double v_max, double a_max) : length_(length), a_(a_max) {
  if (!(length >= 0.0) || !std::isfinite(length))
    throw std::invalid_argument("path length must be finite and >= 0, got " + std::to_string(length));
  if (!(v_max > 0.0) || !(a_max > 0.0)) throw std::invalid_argument("speed and acceleration limits must be positive");
  if (length == 0.0) return;
  if (length >= v_max * v_max / a_max) {
    v_peak_ = v_max;
    t_acc_ = v_max / a_max;
    t_cruise_ = (length - v_max * v_max / a_max) / v_max;
  } else {  // triangular: never reaches the speed limit
    v_peak_ = std::sqrt(length * a_max);
    t_acc_ = v_peak_ / a_max;
    t_cruise_ = 0.0;
  }
  duration_ = 2.0 * t_acc_ + t_cruise_;
}

PathState TrapezoidalProfile::at(double t) const {
  if (duration_ <= 0.0 || t <= 0.0) return {0.0, 0.0, duration_ > 0.0 && t == 0.0 ? a_ : 0.0};
  if (t >= duration_) return {length_, 0.0, 0.0};
  if (t < t_acc_) return {0.5 * a_ * t * t, a_ * t, a_};
  const double s_acc = 0.5 * a_ * t_acc_ * t_acc_;
  if (t < t_acc_ + t_cruise_) return {s_acc + v_peak_ * (t - t_acc_), v_peak_, 0.0};
  const double r = duration_ - t;  // time left: mirror of the acceleration phase
  return {length_ - 0.5 * a_ * r * r, a_ * r, -a_};
}

double TrapezoidalProfile::max_speed_in(double t0, double t1) const {
  if (t1 < t0) std::swap(t0, t1);
  t0 = std::clamp(t0, 0.0, duration_);
  t1 = std::clamp(t1, 0.0, duration_);
  // Speed rises to the peak plateau [t_acc, t_acc + t_cruise] and falls after: check the ends
  // and the plateau start if it lies inside.
  double v = std::max(at(t0).v, at(t1).v);
  if (t0 <= t_acc_ && t1 >= t_acc_) v = v_peak_;
  return v;
}

}  // namespace windres
