#include "windres/geometry/vertical_solid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace windres {

double Frustum::radius_at(double z) const {
  if (z < z_bottom || z > z_top) return 0.0;
  const double h = z_top - z_bottom;
  if (h <= 0.0) return max_radius();
  const double f = (z - z_bottom) / h;
  return r_bottom + f * (r_top - r_bottom);
}

double Frustum::volume() const {
  const double h = z_top - z_bottom;
  return std::numbers::pi * h / 3.0 * (r_bottom * r_bottom + r_bottom * r_top + r_top * r_top);
}

VerticalSolid::VerticalSolid(std::vector<Frustum> parts) : parts_(std::move(parts)) {
  for (const auto& p : parts_) {
    if (!(p.z_top >= p.z_bottom) || !(p.r_top >= 0.0) || !(p.r_bottom >= 0.0) || !std::isfinite(p.z_top) ||
        !std::isfinite(p.z_bottom)) {
      throw std::invalid_argument("frustum needs z_bottom <= z_top and non-negative finite radii");
    }
  }
}

VerticalSolid VerticalSolid::cylinder(double radius, double height) {
  if (!(radius > 0.0) || !(height > 0.0)) throw std::invalid_argument("cylinder needs positive radius and height");
  return VerticalSolid({Frustum{-height / 2.0, height / 2.0, radius, radius}});
}

double VerticalSolid::radius_at(double z) const {
  double r = 0.0;
  for (const auto& p : parts_) r = std::max(r, p.radius_at(z));
  return r;
}

bool VerticalSolid::contains(const Eigen::Vector3d& q) const {
  const double r = std::hypot(q.x(), q.y());
  for (const auto& p : parts_) {
    if (q.z() >= p.z_bottom && q.z() <= p.z_top && r <= p.radius_at(q.z())) return true;
  }
  return false;
}

double VerticalSolid::z_min() const {
  double z = std::numeric_limits<double>::infinity();
  for (const auto& p : parts_) z = std::min(z, p.z_bottom);
  return z;
}

double VerticalSolid::z_max() const {
  double z = -std::numeric_limits<double>::infinity();
  for (const auto& p : parts_) z = std::max(z, p.z_top);
  return z;
}

double VerticalSolid::max_radius() const {
  double r = 0.0;
  for (const auto& p : parts_) r = std::max(r, p.max_radius());
  return r;
}

double VerticalSolid::volume() const {
  double v = 0.0;
  for (const auto& p : parts_) v += p.volume();
  return v;
}

VerticalSolid VerticalSolid::scaled(double k) const {
  if (!(k > 0.0)) throw std::invalid_argument("scale factor must be positive");
  std::vector<Frustum> out = parts_;
  for (auto& p : out) {
    p.z_bottom *= k;
    p.z_top *= k;
    p.r_bottom *= k;
    p.r_top *= k;
  }
  return VerticalSolid(std::move(out));
}

bool VerticalSolid::is_star_shaped_about_centre() const {
  // Each part must contain the segment from the axis point at the centre height... checked by
  // sampling the silhouette: for every boundary point, points towards the centre stay inside.
  constexpr int kSamples = 64;
  for (const auto& p : parts_) {
    for (int i = 0; i <= kSamples; ++i) {
      const double z = p.z_bottom + (p.z_top - p.z_bottom) * i / kSamples;
      const double r = p.radius_at(z);
      for (int j = 1; j < kSamples; ++j) {
        const double f = static_cast<double>(j) / kSamples;
        if (radius_at(z * f) + 1e-12 < r * f) return false;
      }
    }
  }
  return true;
}

std::vector<Frustum> VerticalSolid::circumscribing_cylinders(double slab) const {
  if (!(slab > 0.0)) throw std::invalid_argument("slab height must be positive");
  std::vector<Frustum> out;
  for (const auto& p : parts_) {
    const double h = p.z_top - p.z_bottom;
    if (p.r_top == p.r_bottom || h <= 0.0) {
      out.push_back(Frustum{p.z_bottom, p.z_top, p.max_radius(), p.max_radius()});
      continue;
    }
    const int n = std::max(1, static_cast<int>(std::ceil(h / slab)));
    for (int i = 0; i < n; ++i) {
      const double z0 = p.z_bottom + h * i / n;
      const double z1 = (i + 1 == n) ? p.z_top : p.z_bottom + h * (i + 1) / n;
      const double r = std::max(p.radius_at(z0), p.radius_at(z1));  // linear: max at an end
      out.push_back(Frustum{z0, z1, r, r});
    }
  }
  return out;
}

}  // namespace windres
