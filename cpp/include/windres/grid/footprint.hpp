#pragma once
// Footprints of a drone's buffer profile (paper Sec. V: Tile^∂_i and Tile^ξ_i): for every cell, the
// runs of steps in which the safety buffer or the wind buffer overlaps it at ANY instant of the step
// (conservative: continuous motion within a step is covered). Steps are local to the flight: step 0
// starts when the drone leaves its start; the hover before it and after arrival are open-ended runs.
#include <cstdint>
#include <limits>
#include <vector>

#include "windres/geometry/drone_profile.hpp"
#include "windres/grid/grid_spec.hpp"
#include "windres/motion/straight_line_motion.hpp"
#include "windres/motion/waypoint_path.hpp"

namespace windres {

enum class BufferKind : std::uint8_t { Safety = 0, Wind = 1 };

// 16 bytes: a 16,000-drone show holds about 30 million runs while it is planned and validated.
struct StepRun {
  static constexpr std::int32_t kBeforeStart = std::numeric_limits<std::int32_t>::min();  // hovering at start
  static constexpr std::int32_t kAfterArrival = std::numeric_limits<std::int32_t>::max();  // hovering at goal
  PackedCell cell = 0;
  std::int32_t first = 0;  // first local step (kBeforeStart: since forever)
  std::int32_t last = 0;   // last local step (kAfterArrival: forever)
};
static_assert(sizeof(StepRun) == 16);

struct Footprint {
  std::int64_t flight_steps = 0;  // K = ceil(|Traj| / dt); the drone is at its goal from step K on
  std::vector<StepRun> safety;    // sorted by cell, then first
  std::vector<StepRun> wind;      // empty when computed without wind
  const std::vector<StepRun>& runs(BufferKind k) const { return k == BufferKind::Safety ? safety : wind; }
};

// Cells overlapped by `solid` swept along the segment a -> b (exact for cylinders; frusta are
// covered by circumscribing cylinders of at most half a cell in height), appended to `out`.
void cells_of_swept_solid(const GridSpec& grid, const VerticalSolid& solid, const Eigen::Vector3d& a,
                          const Eigen::Vector3d& b, std::vector<PackedCell>& out);
// The same for the solid's circumscribing cylinders (VerticalSolid::circumscribing_cylinders of half a
// cell), made once by a caller that sweeps one shape over many steps.
void cells_of_swept_cylinders(const GridSpec& grid, const std::vector<Frustum>& cylinders, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b, std::vector<PackedCell>& out);

// Exact test: does the vertical cylinder (radius r, z in [z_lo, z_hi] relative to the moving centre)
// swept with its centre along a -> b overlap the axis-aligned box [lo, hi]?
bool swept_cylinder_overlaps_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, double z_lo, double z_hi,
                                 const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

// The safety and (if with_wind) wind footprint of a straight-line flight.
Footprint compute_footprint(const DroneProfile& profile, const StraightLineMotion& motion, const GridSpec& grid,
                            bool with_wind);

// The footprint of a sampled trajectory (e.g. a predicted deviated flight): positions every
// sample_dt seconds from the start of the flight, linear between samples; over each sample
// interval the buffers are swept from the first sample to the second plus the stopping distance
// for the interval's velocity. The drone hovers at the first sample before and at the last after.
Footprint compute_footprint_sampled(const DroneProfile& profile, const std::vector<Eigen::Vector3d>& positions,
                                    double sample_dt, const GridSpec& grid, bool with_wind);

// The footprint of a detour whose segments all leave on grid steps (WaypointPath::step_aligned):
// each segment's straight-line footprint shifted to its step, holds at the waypoints included.
Footprint compute_footprint_path(const DroneProfile& profile, const WaypointPath& path, const GridSpec& grid,
                                 bool with_wind);

}  // namespace windres
