#include "windres/sim/downwash_model.hpp"

#include <algorithm>
#include <limits>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace windres::sim {

namespace {
constexpr double kLn2 = 0.69314718055994530942;
}

void DownwashParams::check() const {
  auto positive = [](double v, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("downwash parameters: ") + what + " must be finite and > 0, got " +
                                  std::to_string(v));
  };
  positive(air_density, "air_density");
  positive(gravity, "gravity");
  positive(spreading_rate, "spreading_rate");
  positive(cutoff_speed, "cutoff_speed");
  if (!(push_exponent >= 1.0 && push_exponent <= 2.0))
    throw std::invalid_argument("downwash parameters: push_exponent must be in [1, 2], got " +
                                std::to_string(push_exponent));
  if (!(push_coefficient >= 0.0) || !std::isfinite(push_coefficient))
    throw std::invalid_argument("downwash parameters: push_coefficient must be finite and >= 0, got " +
                                std::to_string(push_coefficient));
}

DownwashModel::DownwashModel(const DroneParams& drone, const DownwashParams& params) : params_(params) {
  drone.check();
  params.check();
  const double rho = params.air_density;
  const double thrust = drone.mass * params.gravity;                       // hover: T = m g
  const double disk = std::numbers::pi * drone.rotor_radius * drone.rotor_radius;  // per rotor
  v_h_ = std::sqrt(thrust / (drone.rotor_count * 2.0 * rho * disk));       // momentum theory
  u0_ = 2.0 * v_h_;                                                         // far-wake velocity
  // Gaussian jet u0 exp(-ln2 r^2 / r0^2) carrying the whole momentum flux J = T:
  // J = rho pi u0^2 r0^2 / (2 ln2).
  r0_ = std::sqrt(2.0 * kLn2 * thrust / (std::numbers::pi * rho)) / u0_;
  k_ = 0.5 * rho * params.push_coefficient * drone.rotor_count * disk / drone.mass;

  const double cut = params.cutoff_speed;
  // Depth below which the centreline is slower than the cutoff (u_c decreasing for large s).
  double s = r0_;
  while (centreline_speed(s) > cut && s < 1e3) s *= 1.1;
  reach_below_ = s;
  // Height above where the inflow is slower than the cutoff.
  double h = r0_;
  while (centreline_speed(-h) > cut && h < 1e3) h *= 1.1;
  reach_above_ = h;
  // Largest radius where the Gaussian profile exceeds the cutoff, over all depths.
  double rmax = 0.0;
  const int samples = 400;
  for (int i = 0; i <= samples; ++i) {
    const double z = -reach_above_ + (reach_above_ + reach_below_) * i / samples;
    const double uc = centreline_speed(z);
    if (uc <= cut) continue;
    const double rh = half_width(z);
    rmax = std::max(rmax, rh * std::sqrt(std::log(uc / cut) / kLn2));
  }
  reach_radius_hover_ = rmax * 1.02 + 1e-6;
  for (int i = 0; i <= samples; ++i) max_lag_ = std::max(max_lag_, travel_time(reach_below_ * i / samples));
  // Depth slabs: edges at heights -reach_below * (1, 0.6, 0.3, 0.1), then up to reach_above;
  // radius and lag bounds from dense sampling, padded.
  const double edges[kSlabs + 1] = {-reach_below_, -0.6 * reach_below_, -0.3 * reach_below_, -0.1 * reach_below_,
                                    reach_above_};
  for (int k = 0; k < kSlabs; ++k) {
    Slab& sl = slabs_[k];
    sl.z_low = edges[k];
    sl.z_high = edges[k + 1];
    sl.lag_min = std::numeric_limits<double>::infinity();
    sl.lag_max = 0.0;
    sl.radius = 0.0;
    const int m = 1000;
    for (int i = 0; i <= m; ++i) {
      const double z = sl.z_low + (sl.z_high - sl.z_low) * i / m;
      const double tau = travel_time(-z);
      sl.lag_min = std::min(sl.lag_min, tau);
      sl.lag_max = std::max(sl.lag_max, tau);
      const double uc = centreline_speed(-z);
      if (uc > cut) sl.radius = std::max(sl.radius, half_width(-z) * std::sqrt(std::log(uc / cut) / kLn2));
    }
    sl.lag_min = std::max(0.0, sl.lag_min * 0.98 - 1e-6);
    sl.lag_max = sl.lag_max * 1.02 + 1e-6;
    sl.radius = sl.radius * 1.02 + 1e-6;
  }
  exp_table_.resize(kExpSamples + 1);
  for (int i = 0; i <= kExpSamples; ++i) exp_table_[i].value = std::exp(-kExpRange * i / kExpSamples);
  for (int i = 0; i < kExpSamples; ++i) exp_table_[i].step = exp_table_[i + 1].value - exp_table_[i].value;
  // Table of the axial functions over [-reach_above, reach_below] (about 1 mm spacing).
  const int count = 4096;
  table_lo_ = -reach_above_;
  const double step = (reach_above_ + reach_below_) / (count - 1);
  table_inv_step_ = 1.0 / step;
  table_last_ = static_cast<double>(count);
  table_.resize(count + 1);
  for (int i = 0; i <= count; ++i) {
    const double z = table_lo_ + step * i;
    const double rh = half_width(z);
    const double uc = centreline_speed(z);
    table_[i] =
        Sample{uc, kLn2 / (rh * rh), travel_time(z), uc > 0.0 ? std::log(uc / cut) : -1e300, 0.0, 0.0, 0.0, 0.0};
  }
  for (int i = 0; i < count; ++i) {
    Sample& a = table_[i];
    const Sample& b = table_[i + 1];
    a.d_speed = b.speed - a.speed;
    a.d_inv_width2 = b.inv_width2 - a.inv_width2;
    a.d_lag = b.lag - a.lag;
    a.d_log_ratio = b.log_ratio - a.log_ratio;
  }
}

double DownwashModel::half_width(double depth) const {
  if (depth <= 0.0) return r0_;
  const double spread = params_.spreading_rate * depth;
  return std::sqrt(r0_ * r0_ + spread * spread);
}

double DownwashModel::centreline_speed(double depth) const {
  const double disk = 0.5 * u0_ * (1.0 + depth / std::sqrt(depth * depth + r0_ * r0_));
  if (depth <= 0.0) return disk;
  return disk * r0_ / half_width(depth);
}

double DownwashModel::travel_time(double depth) const {
  if (depth <= 0.0) return 0.0;
  return depth / centreline_speed(0.5 * depth);
}

Eigen::Vector3d DownwashModel::air_velocity_exact(const Eigen::Vector3d& source, const Eigen::Vector3d& source_velocity,
                                                  const Eigen::Vector3d& point) const {
  const double s = source.z() - point.z();
  const double tau = travel_time(s);
  const double dx = point.x() - (source.x() - source_velocity.x() * tau);
  const double dy = point.y() - (source.y() - source_velocity.y() * tau);
  const double rh = half_width(s);
  const double u = centreline_speed(s) * std::exp(-kLn2 * (dx * dx + dy * dy) / (rh * rh)) - params_.cutoff_speed;
  return Eigen::Vector3d(0.0, 0.0, u > 0.0 ? -u : 0.0);
}

double DownwashModel::hover_speed(double height, double radius) const {
  const double s = -height;
  const double rh = half_width(s);
  return centreline_speed(s) * std::exp(-kLn2 * radius * radius / (rh * rh));
}

}  // namespace windres::sim
