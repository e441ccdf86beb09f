#include "windres/geometry/wind_readings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace windres {

namespace {
double min_step(const std::vector<double>& v) {
  double s = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < v.size(); ++i) s = std::min(s, v[i] - v[i - 1]);
  return std::isfinite(s) ? s : 0.0;
}

void check_axis(const std::vector<double>& v, const char* what) {
  if (v.empty()) throw std::invalid_argument(std::string("wind readings: no ") + what);
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]))
      throw std::invalid_argument(std::string("wind readings: ") + what + " entry " + std::to_string(i) +
                                  " is not finite");
    if (i > 0 && !(v[i] > v[i - 1]))
      throw std::invalid_argument(std::string("wind readings: ") + what + " must be strictly increasing (entry " +
                                  std::to_string(i) + ")");
  }
}

struct Corner {
  double depth;   // below the centre (m), may be negative above
  double radius;  // m
};

double shape_volume(double h_c, double radius, double depth, double r_bottom) {
  const double cyl = std::numbers::pi * radius * radius * h_c;
  const double h = depth - h_c;
  const double frustum = std::numbers::pi * h / 3.0 * (radius * radius + radius * r_bottom + r_bottom * r_bottom);
  return cyl + frustum;
}
}  // namespace

void WindReadings::check() const {
  check_axis(heights, "heights");
  check_axis(radii, "radii");
  if (radii.front() < 0.0) throw std::invalid_argument("wind readings: radii must be >= 0");
  if (speeds.size() != heights.size())
    throw std::invalid_argument("wind readings: " + std::to_string(speeds.size()) + " rows of speeds for " +
                                std::to_string(heights.size()) + " heights");
  for (size_t i = 0; i < speeds.size(); ++i) {
    if (speeds[i].size() != radii.size())
      throw std::invalid_argument("wind readings: row " + std::to_string(i) + " has " +
                                  std::to_string(speeds[i].size()) + " speeds for " + std::to_string(radii.size()) +
                                  " radii");
    for (size_t j = 0; j < radii.size(); ++j)
      if (!std::isfinite(speeds[i][j]) || speeds[i][j] < 0.0)
        throw std::invalid_argument("wind readings: speed at height " + std::to_string(heights[i]) + " m, radius " +
                                    std::to_string(radii[j]) + " m must be finite and >= 0");
  }
}

double WindReadings::grid_step_height() const { return min_step(heights); }
double WindReadings::grid_step_radius() const { return min_step(radii); }

VerticalSolid fit_wind_shape(const WindReadings& readings, double threshold) {
  readings.check();
  if (!(threshold > 0.0) || !std::isfinite(threshold))
    throw std::invalid_argument("wind threshold V_min must be positive, got " + std::to_string(threshold));
  const double pad_h = readings.grid_step_height() / 2.0;
  const double pad_r = readings.grid_step_radius() / 2.0;

  // Every reading above the threshold stands for the grid cell around it: keep the cell's outer
  // corners. Below the centre they constrain the cylinder + cone; above it, a cap cylinder.
  std::vector<Corner> below;
  double cap_height = 0.0, cap_radius = 0.0;
  for (size_t i = 0; i < readings.heights.size(); ++i) {
    for (size_t j = 0; j < readings.radii.size(); ++j) {
      if (readings.speeds[i][j] <= threshold) continue;
      const double r = readings.radii[j] + pad_r;
      for (double z : {readings.heights[i] - pad_h, readings.heights[i] + pad_h}) {
        if (z > 0.0) {
          cap_height = std::max(cap_height, z);
          cap_radius = std::max(cap_radius, r);
        } else {
          below.push_back({-z, r});
        }
      }
      if (readings.heights[i] - pad_h < 0.0 && readings.heights[i] + pad_h > 0.0) below.push_back({0.0, r});
    }
  }
  if (below.empty() && cap_height == 0.0)
    throw std::invalid_argument("wind readings: no reading exceeds the threshold V_min = " + std::to_string(threshold) +
                                " m/s");

  std::vector<Frustum> parts;
  if (cap_height > 0.0) parts.push_back(Frustum{0.0, cap_height, cap_radius, cap_radius});
  if (below.empty()) return VerticalSolid(std::move(parts));

  double depth = 0.0, r_all = 0.0;
  for (const auto& c : below) {
    depth = std::max(depth, c.depth);
    r_all = std::max(r_all, c.radius);
  }
  if (depth <= 0.0) {
    parts.push_back(Frustum{-pad_h, 0.0, r_all, r_all});
    return VerticalSolid(std::move(parts));
  }

  // Search the cylinder depth h_c and radius R; the cone below takes the least slope that covers
  // every corner, capped at R / h_c so the solid stays star-shaped about the centre.
  std::vector<double> candidates{0.0, depth};
  for (const auto& c : below) candidates.push_back(c.depth);
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());

  double best_volume = std::numeric_limits<double>::infinity();
  Frustum best_cyl{}, best_cone{};
  for (double h_c : candidates) {
    double r0 = 0.0, r_star = 0.0;
    for (const auto& c : below) {
      if (c.depth <= h_c) r0 = std::max(r0, c.radius);
      else if (h_c > 0.0) r_star = std::max(r_star, c.radius * h_c / c.depth);
    }
    const double r_min = std::max(r0, r_star);
    constexpr int kRadiusSteps = 48;
    for (int k = 0; k <= kRadiusSteps; ++k) {
      const double radius = r_min + (std::max(r_all, r_min) - r_min) * k / kRadiusSteps;
      if (radius <= 0.0) continue;
      double r_bottom = radius;
      if (depth > h_c) {
        double slope = -radius / (depth - h_c);
        for (const auto& c : below)
          if (c.depth > h_c) slope = std::max(slope, (c.radius - radius) / (c.depth - h_c));
        if (h_c > 0.0 && slope > radius / h_c + 1e-12) continue;  // not star-shaped: larger R needed
        r_bottom = std::max(0.0, radius + slope * (depth - h_c));
      }
      const double v = shape_volume(h_c, radius, depth, r_bottom);
      if (v < best_volume) {
        best_volume = v;
        best_cyl = Frustum{-h_c, 0.0, radius, radius};
        best_cone = Frustum{-depth, -h_c, r_bottom, radius};
      }
    }
  }
  if (best_cyl.z_top - best_cyl.z_bottom > 0.0) parts.push_back(best_cyl);
  if (best_cone.z_top - best_cone.z_bottom > 0.0) parts.push_back(best_cone);
  return VerticalSolid(std::move(parts));
}

}  // namespace windres
