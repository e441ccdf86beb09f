#include "windres/motion/smooth_pairs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "windres/parallel.hpp"

namespace windres {

namespace {

struct Point {
  double x, y, z;
};

Point at_sample(const double* data, const SampledDrones& at, int s, int i) {
  const double* p = data + (static_cast<std::size_t>(s) * at.drones + i) * 3;
  return {p[0], p[1], p[2]};
}

double norm3(const Point& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }

// The stopping point p + kappa v.
Point stopping_point(const Point& p, const Point& v, double kappa) {
  return {p.x + kappa * v.x, p.y + kappa * v.y, p.z + kappa * v.z};
}

// One drone at one sample: its position, stopping point, speed and stopping scale.
struct DroneAt {
  Point pos, stop;
  double speed, kappa;
};

DroneAt drone_at(const SampledDrones& at, int s, int i) {
  const Point p = at_sample(at.positions, at, s, i), v = at_sample(at.velocities, at, s, i);
  const double kappa = at.kappas[static_cast<std::size_t>(s) * at.drones + i];
  return {p, stopping_point(p, v, kappa), norm3(v), kappa};
}

// Midpoint of i's stopping segment less midpoint of j's.
Point centre_between(const DroneAt& a, const DroneAt& b) {
  return {0.5 * (a.pos.x + a.stop.x) - 0.5 * (b.pos.x + b.stop.x),
          0.5 * (a.pos.y + a.stop.y) - 0.5 * (b.pos.y + b.stop.y),
          0.5 * (a.pos.z + a.stop.z) - 0.5 * (b.pos.z + b.stop.z)};
}

void check_size(const std::vector<double>& v, std::size_t size, const char* name) {
  if (v.size() != size)
    throw std::invalid_argument(std::string("SmoothPairs: ") + name + " needs " + std::to_string(size) +
                                " values, got " + std::to_string(v.size()));
}

}  // namespace

// One pair at one sample: the gaps along each direction to the capped and the whole cylinder,
// what each needs, the other drone's far end along it, the margins, and the separating directions.
struct SmoothPairs::Gap {
  double gap;
  double gap_h, gap_v, full_h, full_v;
  double radius, half, radius_full, half_full;
  double far_h, far_v, margin_h, margin_v;
  double normal_x, normal_y, sign;
  bool within_caps, both;
};

SmoothPairs::SmoothPairs(SmoothPairSettings settings, int drones, int samples, std::vector<double> cap_radius,
                         std::vector<double> cap_half, std::vector<double> margin_radius,
                         std::vector<double> margin_half, std::vector<std::uint8_t> both,
                         std::vector<std::uint8_t> relaxed)
    : settings_(settings),
      n_(drones),
      samples_(samples),
      cap_radius_(std::move(cap_radius)),
      cap_half_(std::move(cap_half)),
      margin_radius_(std::move(margin_radius)),
      margin_half_(std::move(margin_half)),
      both_(std::move(both)),
      relaxed_(std::move(relaxed)) {
  if (drones < 0 || samples < 1) throw std::invalid_argument("SmoothPairs: needs drones >= 0 and samples >= 1");
  const std::size_t per_pair = static_cast<std::size_t>(drones) * drones * samples;
  check_size(cap_radius_, per_pair, "cap_radius");
  check_size(cap_half_, per_pair, "cap_half");
  check_size(margin_radius_, per_pair, "margin_radius");
  check_size(margin_half_, per_pair, "margin_half");
  if (both_.size() != per_pair) throw std::invalid_argument("SmoothPairs: both needs one flag per pair and sample");
  if (relaxed_.size() != static_cast<std::size_t>(drones) * drones)
    throw std::invalid_argument("SmoothPairs: relaxed needs one flag per pair");
}

std::vector<int> SmoothPairs::near_drones(int i, const SampledDrones& at) const {
  const double within = settings_.near + settings_.margin + settings_.prune_slack;
  std::vector<std::uint8_t> near(n_, 0);
  for (int s = 0; s < at.samples; ++s) {
    const DroneAt a = drone_at(at, s, i);
    for (int j = 0; j < n_; ++j) {
      if (near[j] || j == i) continue;
      const DroneAt b = drone_at(at, s, j);
      const Point c = centre_between(a, b);
      const double reach = 0.5 * (a.kappa * a.speed + b.kappa * b.speed);
      const double speed = std::max(a.speed, b.speed);
      const double radius = std::max(settings_.partial.radius, settings_.full.radius_at(speed));
      const double half = std::max(settings_.partial.half_height, settings_.full.half_height_at(speed));
      const double lower = std::max(std::hypot(c.x, c.y) - radius, std::abs(c.z) - half) - reach;
      if (lower < within) near[j] = 1;
    }
  }
  std::vector<int> out;
  for (int j = 0; j < n_; ++j)
    if (near[j]) out.push_back(j);
  return out;
}

SmoothPairs::Gap SmoothPairs::gap_at(int i, int j, int s, const SampledDrones& at) const {
  const DroneAt a = drone_at(at, s, i), b = drone_at(at, s, j);
  const Point c = centre_between(a, b);
  const std::size_t k = pair_sample(i, j, s);
  const bool relaxed = relaxed_[static_cast<std::size_t>(i) * n_ + j] != 0;
  Gap g{};
  // The wind grows with its own drone's speed and blows down: both sizes grow with the upper
  // drone's speed, the radius with the faster one's where the two are level.
  const double upper = c.z >= 0 ? a.speed : b.speed;
  const double fast = std::abs(c.z) < settings_.level_band ? std::max(a.speed, b.speed) : upper;
  const GrowingCylinder& sep = relaxed ? settings_.partial : settings_.full;
  const double rest_r = sep.radius_at(0.0), rest_h = sep.half_height_at(0.0);
  g.radius_full = sep.radius_at(fast);
  g.half_full = sep.half_height_at(upper);
  g.radius = std::min(rest_r, cap_radius_[k]) + (g.radius_full - rest_r);
  g.half = std::min(rest_h, cap_half_[k]) + (g.half_full - rest_h);
  const double dxy = std::sqrt(c.x * c.x + c.y * c.y);
  g.normal_x = dxy > 1e-9 ? c.x / std::max(dxy, 1e-9) : 1.0;
  g.normal_y = dxy > 1e-9 ? c.y / std::max(dxy, 1e-9) : 0.0;
  g.sign = c.z >= 0 ? 1.0 : -1.0;
  // j's far end along each direction; i's nearer end must clear it.
  const auto project = [&](const Point& e) { return g.normal_x * e.x + g.normal_y * e.y; };
  g.far_h = std::max(project(b.pos), project(b.stop));
  g.far_v = std::max(g.sign * b.pos.z, g.sign * b.stop.z);
  const double span_h = std::min(project(a.pos), project(a.stop)) - g.far_h;
  const double span_v = std::min(g.sign * a.pos.z, g.sign * a.stop.z) - g.far_v;
  g.gap_h = span_h - g.radius;
  g.gap_v = span_v - g.half;
  g.full_h = span_h - g.radius_full;
  g.full_v = span_v - g.half_full;
  g.both = both_[k] != 0;
  g.within_caps = g.both && std::max(g.full_h, g.full_v) < std::min(g.gap_h, g.gap_v);
  g.gap =
      g.within_caps ? std::min(g.gap_h, g.gap_v) : (g.both ? std::max(g.full_h, g.full_v) : std::max(g.gap_h, g.gap_v));
  g.margin_h = margin_radius_[k];
  g.margin_v = margin_half_[k];
  return g;
}

std::vector<double> SmoothPairs::gaps(int i, const SampledDrones& at, const std::vector<int>& others) const {
  std::vector<double> out(static_cast<std::size_t>(at.samples) * others.size());
  for (int s = 0; s < at.samples; ++s)
    for (std::size_t c = 0; c < others.size(); ++c) out[s * others.size() + c] = gap_at(i, others[c], s, at).gap;
  return out;
}

std::pair<double, double> SmoothPairs::shortfalls(int i, const SampledDrones& at) const {
  double beyond_clear = -std::numeric_limits<double>::infinity(), beyond_accept = beyond_clear;
  const std::vector<int> near = near_drones(i, at);
  for (int s = 0; s < at.samples; ++s) {
    for (int j : near) {
      const Gap g = gap_at(i, j, s, at);
      const double spare = settings_.accept * (g.gap_v - g.margin_v > g.gap_h - g.margin_h ? g.margin_v : g.margin_h);
      beyond_clear = std::max(beyond_clear, -g.gap);
      beyond_accept = std::max(beyond_accept, spare - g.gap);
    }
  }
  return {beyond_clear, beyond_accept};
}

std::vector<double> SmoothPairs::all_shortfalls(const SampledDrones& at, int threads) const {
  std::vector<double> out(2 * static_cast<std::size_t>(n_));
  parallel_for(n_, threads, [&](std::size_t i) {
    const auto [clear, accept] = shortfalls(static_cast<int>(i), at);
    out[2 * i] = clear;
    out[2 * i + 1] = accept;
  });
  return out;
}

PairRows SmoothPairs::rows(int i, const SampledDrones& at) const {
  // One row along the direction each close pair is clearer along (the whole cylinder's where it
  // must clear that), and a second along the other direction where it is within both caps.
  struct Row {
    int s;
    double low, wx, wy, wz;
  };
  std::vector<Row> first, second;
  const std::vector<int> near = near_drones(i, at);
  const auto row_of = [](int s, const Gap& g, bool whole, bool vertical) {
    const double need_h = whole ? g.radius_full : g.radius, need_v = whole ? g.half_full : g.half;
    if (vertical) return Row{s, need_v + g.far_v + g.margin_v, 0.0, 0.0, g.sign};
    return Row{s, need_h + g.far_h + g.margin_h, g.normal_x, g.normal_y, 0.0};
  };
  for (int s = 0; s < at.samples; ++s) {
    for (int j : near) {
      const Gap g = gap_at(i, j, s, at);
      if (!(g.gap < settings_.near + settings_.margin)) continue;
      const bool whole = g.both && !g.within_caps;
      const bool vertical = (whole ? g.full_v : g.gap_v) > (whole ? g.full_h : g.gap_h);
      first.push_back(row_of(s, g, whole, vertical));
      if (g.within_caps) second.push_back(row_of(s, g, false, !vertical));
    }
  }
  first.insert(first.end(), second.begin(), second.end());
  // Both ends of i's stopping segment (one when it is nearly at rest).
  PairRows out;
  for (int pass = 0; pass < 2; ++pass) {
    for (const Row& r : first) {
      const double kappa = at.kappas[static_cast<std::size_t>(r.s) * at.drones + i];
      if (pass == 1 && !(kappa * norm3(at_sample(at.velocities, at, r.s, i)) > 0.005)) continue;
      out.samples.push_back(r.s);
      out.weights.insert(out.weights.end(), {r.wx, r.wy, r.wz});
      out.kappas.push_back(pass == 0 ? 0.0 : kappa);
      out.lows.push_back(r.low);
    }
  }
  return out;
}

}  // namespace windres
