#pragma once
// Rest-to-rest trapezoidal velocity profile along a path of given length (paper Sec. III: the motion
// plans are straight lines flown within speed and acceleration limits).
namespace windres {

struct PathState {
  double s = 0.0;  // distance along the path (m)
  double v = 0.0;  // speed (m/s)
  double a = 0.0;  // acceleration along the path (m/s^2)
};

class TrapezoidalProfile {
 public:
  TrapezoidalProfile() = default;
  TrapezoidalProfile(double length, double v_max, double a_max);

  double length() const { return length_; }
  double duration() const { return duration_; }
  double peak_speed() const { return v_peak_; }
  double accel_time() const { return t_acc_; }
  double cruise_time() const { return t_cruise_; }
  double acceleration() const { return a_; }
  PathState at(double t) const;  // clamped to [0, duration]
  // Largest speed reached within [t0, t1].
  double max_speed_in(double t0, double t1) const;

 private:
  double length_ = 0.0, a_ = 0.0, v_peak_ = 0.0, t_acc_ = 0.0, t_cruise_ = 0.0, duration_ = 0.0;
};

}  // namespace windres
