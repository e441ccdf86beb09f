#pragma once
// Downwash (rotor wake) of a drone as an axisymmetric turbulent jet (docs/simulator.md):
//  - momentum theory (Leishman, "Principles of Helicopter Aerodynamics", ch. 2): hover induced
//    velocity v_h = sqrt(T / (2 rho A)) per rotor, fully contracted wake velocity 2 v_h, and the
//    axial induced velocity of an actuator disk w(s) = v_h (1 + s / sqrt(s^2 + r0^2)) (vortex-
//    cylinder result; inflow above the disk, acceleration below it);
//  - the self-similar round jet (Pope, "Turbulent Flows", sec. 5.1): Gaussian radial profile,
//    half-width growing linearly with the spreading rate S, centreline speed decaying as 1/s so
//    that the momentum flux (= thrust T = m g) is conserved;
//  - a moving drone leaves its wake behind: the jet axis at depth s is where the drone was
//    tau(s) = s / u_c(s / 2) seconds ago (the travel time of the air down to depth s).
// A drone inside another's jet is pushed with acceleration k v_h w, w the air velocity
// (k = 0.5 rho C A_rotors / m): the linearised thrust deficit of rotors in an axial inflow,
// Delta T / T = -C w / (4 v_h); C = 2.0 calibrated on the Neural-Swarm flights (Shi et al. 2020).
// (push_exponent = 2 gives the drag-like law k |w| w instead.)
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "windres/sim/drone_params.hpp"

namespace windres::sim {

struct DownwashParams {
  double air_density = 1.225;    // kg/m^3
  double gravity = 9.81;         // m/s^2
  double spreading_rate = 0.30;  // S: d(half-width)/d(depth), calibrated (docs/simulator.md)
  double push_coefficient = 2.0; // C: effective drag coefficient on the rotor disk area, calibrated
  double push_exponent = 1.0;    // p in a = k v_h^(2-p) |w|^(p-1) w: 1 thrust deficit (calibrated), 2 drag
  double cutoff_speed = 0.4;     // m/s: jets count only their speed above this (continuous truncation)
  void check() const;
};

// Derived jet of one drone type (all drones of a simulation share one type).
class DownwashModel {
 public:
  DownwashModel() = default;
  DownwashModel(const DroneParams& drone, const DownwashParams& params);

  const DownwashParams& params() const { return params_; }
  double hover_induced_velocity() const { return v_h_; }  // per rotor, at the disk (m/s)
  double exit_velocity() const { return u0_; }           // 2 v_h, fully contracted wake
  double core_radius() const { return r0_; }             // jet half-width at the disk (m)
  double push_gain() const { return k_; }                // k (1/m); a = k v_h w for the linear law

  double half_width(double depth) const;       // r_1/2(s) (m); s = depth below the source centre
  double centreline_speed(double depth) const;  // u_c(s) (m/s); s < 0 is the inflow above
  double travel_time(double depth) const;       // tau(s) (s), 0 above the drone
  // Effective air velocity at `point` caused by a drone at `source` moving with
  // `source_velocity`: the jet speed minus the cutoff speed where positive (a continuous
  // truncation), downwards; from a table of the axial functions (linear interpolation).
  Eigen::Vector3d air_velocity(const Eigen::Vector3d& source, const Eigen::Vector3d& source_velocity,
                               const Eigen::Vector3d& point) const {
    const double x = table_position(source.z() - point.z());
    if (!in_table(x)) return air_velocity_exact(source, source_velocity, point);
    return Eigen::Vector3d(0.0, 0.0, tabulated_air_z(x, source, source_velocity, point));
  }
  // Its vertical component (the jet blows straight down), for the simulator's inner loop: the
  // table gives it within the tabulated depths, and beyond them the jet is slower than the cutoff
  // everywhere (the depths were chosen so: `reach_below`, `reach_above`), i.e. it is zero, as
  // air_velocity_exact gives there.
  double air_z(const Eigen::Vector3d& source, const Eigen::Vector3d& source_velocity,
               const Eigen::Vector3d& point) const {
    const double x = table_position(source.z() - point.z());
    return in_table(x) ? tabulated_air_z(x, source, source_velocity, point) : 0.0;
  }
  // The same without the table (reference for tests and outside the tabulated depths).
  Eigen::Vector3d air_velocity_exact(const Eigen::Vector3d& source, const Eigen::Vector3d& source_velocity,
                                     const Eigen::Vector3d& point) const;
  // Acceleration of a drone at `point` pushed by that air (no truncation).
  Eigen::Vector3d push(const Eigen::Vector3d& air) const {
    if (params_.push_exponent == 1.0) return (k_ * v_h_) * air;
    const double u = air.norm();
    if (params_.push_exponent == 2.0) return k_ * u * air;
    if (u <= 0.0) return Eigen::Vector3d::Zero();
    return k_ * std::pow(v_h_, 2.0 - params_.push_exponent) * std::pow(u, params_.push_exponent - 1.0) * air;
  }
  // Air speed around a hovering drone at height h (relative to its centre, negative below) and
  // radius r from its axis: the "anemometer reading" of the model.
  double hover_speed(double height, double radius) const;

  // Region outside which a jet is slower than the cutoff speed (for neighbour search).
  double reach_below() const { return reach_below_; }
  double reach_above() const { return reach_above_; }
  double reach_radius_hover() const { return reach_radius_hover_; }
  // Axis-aligned box, relative to the source centre, containing the truncated jet of a source
  // moving with velocity v (the wake axis trails behind by v tau(s), tau <= max lag).
  void reach_box(const Eigen::Vector3d& v, Eigen::Vector3d& lo, Eigen::Vector3d& hi) const {
    for (int a = 0; a < 2; ++a) {
      const double off = -v[a] * max_lag_;
      lo[a] = (off < 0.0 ? off : 0.0) - reach_radius_hover_;
      hi[a] = (off > 0.0 ? off : 0.0) + reach_radius_hover_;
    }
    lo[2] = -reach_below_;
    hi[2] = reach_above_;
  }
  // True if d (point minus source) lies in reach_box(v).
  bool in_reach(const Eigen::Vector3d& d, const Eigen::Vector3d& v) const {
    if (!(d.z() >= -reach_below_ && d.z() <= reach_above_)) return false;
    for (int a = 0; a < 2; ++a) {
      const double off = -v[a] * max_lag_;
      if (d[a] < (off < 0.0 ? off : 0.0) - reach_radius_hover_ || d[a] > (off > 0.0 ? off : 0.0) + reach_radius_hover_)
        return false;
    }
    return true;
  }

  // Tighter boxes for neighbour search: the truncated jet split into depth slabs (heights relative
  // to the source in (z_low, z_high]; slab 0 is the deepest), each with the Gaussian radius above
  // the cutoff and the wake's trailing lag range over its depths. Outside every slab box the jet
  // is slower than the cutoff (air_velocity is exactly zero there; tested).
  static constexpr int kSlabs = 4;
  struct Slab {
    double z_low, z_high, lag_min, lag_max, radius;
  };
  const Slab& slab(int k) const { return slabs_[k]; }
  void slab_box(int k, const Eigen::Vector3d& v, Eigen::Vector3d& lo, Eigen::Vector3d& hi) const {
    const Slab& sl = slabs_[k];
    for (int a = 0; a < 2; ++a) {
      const double o1 = -v[a] * sl.lag_min, o2 = -v[a] * sl.lag_max;
      lo[a] = (o1 < o2 ? o1 : o2) - sl.radius;
      hi[a] = (o1 < o2 ? o2 : o1) + sl.radius;
    }
    lo[2] = sl.z_low;
    hi[2] = sl.z_high;
  }

 private:
  // Fractional row of depth s in the table of the axial functions, and whether it lies inside.
  double table_position(double s) const { return (s - table_lo_) * table_inv_step_; }
  bool in_table(double x) const { return x >= 0.0 && x < table_last_; }
  double tabulated_air_z(double x, const Eigen::Vector3d& source, const Eigen::Vector3d& source_velocity,
                         const Eigen::Vector3d& point) const {
    const int k = static_cast<int>(x);  // 0 <= x < table_last_: no unsigned conversion needed
    const double f = x - static_cast<double>(k);
    const Sample& a = table_[k];  // a + f (next - a), the step to the next row stored with it
    const double uc = a.speed + f * a.d_speed;
    const double inv_w2 = a.inv_width2 + f * a.d_inv_width2;
    const double tau = a.lag + f * a.d_lag;
    const double dx = point.x() - (source.x() - source_velocity.x() * tau);
    const double dy = point.y() - (source.y() - source_velocity.y() * tau);
    const double arg = (dx * dx + dy * dy) * inv_w2;
    // Truncation with a continuous taper: only the speed above the cutoff counts (u < cut
    // <=>  arg > ln(u_c / cut) gives zero, without computing the exponential).
    if (arg > a.log_ratio + f * a.d_log_ratio) return 0.0;
    const double u = uc * neg_exp(arg) - params_.cutoff_speed;
    return u > 0.0 ? -u : 0.0;
  }
  // exp(-x) for x >= 0 from a table (relative error < 1e-6 up to kExpRange, std::exp beyond).
  static constexpr double kExpRange = 8.0;
  static constexpr int kExpSamples = 8192;
  double neg_exp(double x) const {
    const double t = x * (kExpSamples / kExpRange);
    if (!(t < static_cast<double>(kExpSamples))) return std::exp(-x);
    const int k = static_cast<int>(t);
    const double f = t - k;
    return exp_table_[k].value + f * exp_table_[k].step;
  }
  // Each row holds its values and the steps to the next row, so that an interpolation reads one
  // cache line (the steps are the differences the interpolation would compute: same results).
  struct ExpSample {
    double value, step;
  };
  std::vector<ExpSample> exp_table_;
  struct alignas(64) Sample {
    double speed, inv_width2, lag, log_ratio;  // u_c(s), ln2 / r_1/2(s)^2, tau(s), ln(u_c / cutoff)
    double d_speed, d_inv_width2, d_lag, d_log_ratio;
  };
  DownwashParams params_;
  std::vector<Sample> table_;
  Slab slabs_[kSlabs] = {};
  double table_lo_ = 0.0, table_inv_step_ = 0.0, table_last_ = 0.0;
  double v_h_ = 0.0, u0_ = 0.0, r0_ = 0.0, k_ = 0.0;
  double reach_below_ = 0.0, reach_above_ = 0.0, reach_radius_hover_ = 0.0, max_lag_ = 0.0;
};

}  // namespace windres::sim
