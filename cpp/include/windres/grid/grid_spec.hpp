#pragma once
// Space-time discretisation of the reservation grid (paper Sec. V): cells are OctoMap keys at a
// resolution, steps are equal time intervals [k dt, (k+1) dt).
#include <Eigen/Core>
#include <cstdint>
#include <octomap/OcTreeKey.h>

namespace windres {

// A cell packed into 64 bits (three 16-bit OctoMap key coordinates), for compact sorting/hashing.
using PackedCell = std::uint64_t;

inline PackedCell pack(const octomap::OcTreeKey& k) {
  return static_cast<PackedCell>(k[0]) | (static_cast<PackedCell>(k[1]) << 16) | (static_cast<PackedCell>(k[2]) << 32);
}
inline octomap::OcTreeKey unpack(PackedCell c) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(c & 0xffff),
                            static_cast<octomap::key_type>((c >> 16) & 0xffff),
                            static_cast<octomap::key_type>((c >> 32) & 0xffff));
}

class GridSpec {
 public:
  GridSpec() : GridSpec(0.1, 0.1) {}
  GridSpec(double cell_size, double step);

  double cell_size() const { return cell_; }
  double step() const { return dt_; }

  // OctoMap's key convention (OcTreeKey = floor(x / resolution) + 2^15 per axis), computed
  // without an octree instance so footprints can be generated in parallel.
  octomap::OcTreeKey key_of(const Eigen::Vector3d& p) const;  // throws if outside the key range
  Eigen::Vector3d cell_min(const octomap::OcTreeKey& k) const;
  Eigen::Vector3d cell_center(const octomap::OcTreeKey& k) const;
  // Step index containing time t (floor) and the first step at or after t (ceil).
  std::int64_t step_floor(double t) const;
  std::int64_t step_ceil(double t) const;

 private:
  double cell_;
  double dt_;
};

}  // namespace windres
