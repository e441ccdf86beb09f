#include "windres/grid/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>
#include <stdexcept>
#include <string>

namespace windres {

namespace {

double dist_point_rect(const Eigen::Vector2d& p, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
  const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
  return std::hypot(dx, dy);
}

double sq_dist_point_rect(const Eigen::Vector2d& p, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
  const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
  return dx * dx + dy * dy;
}

double sq_dist_point_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + s * d - p).squaredNorm();
}

double dist_point_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::sqrt(sq_dist_point_segment(p, a, b));
}

// Liang-Barsky: does segment a->b cross the rectangle?
bool segment_hits_rect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& lo,
                       const Eigen::Vector2d& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = b - a;
  for (int ax = 0; ax < 2; ++ax) {
    if (std::abs(d[ax]) < 1e-15) {
      if (a[ax] < lo[ax] || a[ax] > hi[ax]) return false;
      continue;
    }
    double u0 = (lo[ax] - a[ax]) / d[ax], u1 = (hi[ax] - a[ax]) / d[ax];
    if (u0 > u1) std::swap(u0, u1);
    t0 = std::max(t0, u0);
    t1 = std::min(t1, u1);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

bool swept_cylinder_overlaps_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, double z_lo, double z_hi,
                                 const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  // The swept cylinder meets the box iff the centre path meets box ⊕ (-cylinder), which is the
  // product of a rounded rectangle (xy) and an interval (z): clip the path in z, then test in 2D.
  const double zmin = lo.z() - z_hi, zmax = hi.z() - z_lo;
  double s0 = 0.0, s1 = 1.0;
  const double dz = b.z() - a.z();
  if (std::abs(dz) < 1e-15) {
    if (a.z() < zmin || a.z() > zmax) return false;
  } else {
    double u0 = (zmin - a.z()) / dz, u1 = (zmax - a.z()) / dz;
    if (u0 > u1) std::swap(u0, u1);
    s0 = std::max(s0, u0);
    s1 = std::min(s1, u1);
    if (s0 > s1) return false;
  }
  const Eigen::Vector2d p0 = (a + s0 * (b - a)).head<2>();
  const Eigen::Vector2d p1 = (a + s1 * (b - a)).head<2>();
  const Eigen::Vector2d rlo = lo.head<2>(), rhi = hi.head<2>();
  if (segment_hits_rect(p0, p1, rlo, rhi)) return true;
  const Eigen::Vector2d corners[4] = {rlo, {rhi.x(), rlo.y()}, rhi, {rlo.x(), rhi.y()}};
  // Squared distances decide unless they lie within a relative 1e-9 of r^2 (far beyond rounding);
  // there the distances themselves are compared, exactly as they always were.
  double d2 = std::min(sq_dist_point_rect(p0, rlo, rhi), sq_dist_point_rect(p1, rlo, rhi));
  for (const auto& c : corners) d2 = std::min(d2, sq_dist_point_segment(c, p0, p1));
  const double r2 = r * r;
  if (d2 > r2 * (1.0 + 1e-9)) return false;
  if (d2 < r2 * (1.0 - 1e-9)) return true;
  double d = std::min(dist_point_rect(p0, rlo, rhi), dist_point_rect(p1, rlo, rhi));
  for (const auto& c : corners) d = std::min(d, dist_point_segment(c, p0, p1));
  return d <= r;
}

void cells_of_swept_solid(const GridSpec& grid, const VerticalSolid& solid, const Eigen::Vector3d& a,
                          const Eigen::Vector3d& b, std::vector<PackedCell>& out) {
  cells_of_swept_cylinders(grid, solid.circumscribing_cylinders(0.5 * grid.cell_size()), a, b, out);
}

void cells_of_swept_cylinders(const GridSpec& grid, const std::vector<Frustum>& cylinders, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b, std::vector<PackedCell>& out) {
  const double cell = grid.cell_size();
  // Each cell of the cylinders' joint key box is tested once, against the cylinders whose own key
  // box holds it, until one overlaps it: the union of the cylinders' cells, without testing a cell
  // again for every thin slab that reaches it.
  struct Slab {
    const Frustum* cylinder;
    octomap::OcTreeKey k0, k1;
    double reach2;  // cells whose centre lies farther than this (squared, in xy) from a -> b cannot overlap
  };
  thread_local std::vector<Slab> slabs;
  thread_local std::vector<const Slab*> layer;
  slabs.clear();
  // A cell's points lie within half its xy diagonal of its centre; the margin of 1e-6 m keeps every
  // cell the exact test could still find.
  const double half_diagonal = 0.5 * std::sqrt(2.0) * cell;
  octomap::OcTreeKey lo_key(0, 0, 0), hi_key(0, 0, 0);  // set from the first slab below
  for (const Frustum& cyl : cylinders) {
    const double r = cyl.r_top;
    const Eigen::Vector3d lo(std::min(a.x(), b.x()) - r, std::min(a.y(), b.y()) - r,
                             std::min(a.z(), b.z()) + cyl.z_bottom);
    const Eigen::Vector3d hi(std::max(a.x(), b.x()) + r, std::max(a.y(), b.y()) + r,
                             std::max(a.z(), b.z()) + cyl.z_top);
    const double reach = r + half_diagonal + 1e-6;
    const Slab slab{&cyl, grid.key_of(lo), grid.key_of(hi), reach * reach};
    for (int ax = 0; ax < 3; ++ax) {
      lo_key[ax] = slabs.empty() ? slab.k0[ax] : std::min(lo_key[ax], slab.k0[ax]);
      hi_key[ax] = slabs.empty() ? slab.k1[ax] : std::max(hi_key[ax], slab.k1[ax]);
    }
    slabs.push_back(slab);
  }
  if (slabs.empty()) return;
  // The centres' squared xy distances from a -> b, once per column (every layer shares them).
  const Eigen::Vector2d a2 = a.head<2>(), b2 = b.head<2>();
  const unsigned nx = hi_key[0] - lo_key[0] + 1u, ny = hi_key[1] - lo_key[1] + 1u;
  thread_local std::vector<double> centre2;
  centre2.resize(static_cast<std::size_t>(nx) * ny);
  for (unsigned y = 0; y < ny; ++y)
    for (unsigned x = 0; x < nx; ++x) {
      const octomap::OcTreeKey k(lo_key[0] + x, lo_key[1] + y, lo_key[2]);
      centre2[y * nx + x] = sq_dist_point_segment(grid.cell_center(k).head<2>(), a2, b2);
    }
  // Layers, rows, columns: the cells come out in the order of their packed keys.
  for (unsigned z = lo_key[2]; z <= hi_key[2]; ++z) {
    layer.clear();
    for (const Slab& s : slabs)
      if (z >= s.k0[2] && z <= s.k1[2]) layer.push_back(&s);
    for (unsigned y = lo_key[1]; y <= hi_key[1]; ++y) {
      for (unsigned x = lo_key[0]; x <= hi_key[0]; ++x) {
        const double c2 = centre2[(y - lo_key[1]) * nx + (x - lo_key[0])];
        const octomap::OcTreeKey k(x, y, z);
        const Eigen::Vector3d cmin = grid.cell_min(k);
        const Eigen::Vector3d cmax = cmin + Eigen::Vector3d::Constant(cell);
        for (const Slab* sp : layer) {
          const Slab& s = *sp;
          if (c2 <= s.reach2 && x >= s.k0[0] && x <= s.k1[0] && y >= s.k0[1] && y <= s.k1[1] &&
              swept_cylinder_overlaps_box(a, b, s.cylinder->r_top, s.cylinder->z_bottom, s.cylinder->z_top, cmin,
                                          cmax)) {
            out.push_back(pack(k));
            break;
          }
        }
      }
    }
  }
}

namespace {

// Merges per-step cell sets into runs of consecutive steps. The runs still open (the previous
// step's cells) are kept sorted by cell, so each step is one merge with them, without hashing.
class RunBuilder {
 public:
  void add_step(std::int64_t step, std::vector<PackedCell>& cells) {
    if (!std::is_sorted(cells.begin(), cells.end())) std::sort(cells.begin(), cells.end());  // one sweep: sorted
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    next_.clear();
    std::size_t j = 0;
    for (PackedCell c : cells) {
      while (j < open_.size() && open_[j].cell < c) ++j;
      if (j < open_.size() && open_[j].cell == c) {
        runs_[open_[j].run].last = step;
        next_.push_back(open_[j]);
      } else {
        next_.push_back(Open{c, runs_.size()});
        runs_.push_back(StepRun{c, static_cast<std::int32_t>(step), static_cast<std::int32_t>(step)});
      }
    }
    open_.swap(next_);
  }
  // Open the runs of the start cells into the past and the goal cells into the future.
  std::vector<StepRun> finish(const std::vector<PackedCell>& start_cells, const std::vector<PackedCell>& goal_cells,
                              std::int64_t flight_steps) {
    std::unordered_set<PackedCell> goal(goal_cells.begin(), goal_cells.end());
    for (const Open& o : open_) {  // the last step's cells: flight_steps - 1
      if (goal.count(o.cell)) {
        runs_[o.run].last = StepRun::kAfterArrival;
        goal.erase(o.cell);
      }
    }
    for (PackedCell c : goal)
      runs_.push_back(StepRun{c, static_cast<std::int32_t>(flight_steps), StepRun::kAfterArrival});
    std::unordered_set<PackedCell> start(start_cells.begin(), start_cells.end());
    for (auto& run : runs_)
      if (run.first == 0 && start.count(run.cell)) run.first = StepRun::kBeforeStart;
    std::sort(runs_.begin(), runs_.end(), [](const StepRun& x, const StepRun& y) {
      return x.cell != y.cell ? x.cell < y.cell : x.first < y.first;
    });
    runs_.shrink_to_fit();  // kept for the whole plan, thousands of drones: no spare capacity
    return std::move(runs_);
  }

 private:
  struct Open {
    PackedCell cell;
    std::size_t run;  // index in runs_
  };
  std::vector<Open> open_, next_;
  std::vector<StepRun> runs_;
};

std::vector<PackedCell> cells_at_rest(const GridSpec& grid, const VerticalSolid& solid, const Eigen::Vector3d& p) {
  std::vector<PackedCell> cells;
  cells_of_swept_solid(grid, solid, p, p, cells);
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

// The runs of a flight plus its hover: open into the past at the start, into the future at the goal.
std::vector<StepRun> finish_runs(RunBuilder& builder, const GridSpec& grid, const VerticalSolid& hover_shape,
                                 const Eigen::Vector3d& start, const Eigen::Vector3d& goal, std::int64_t flight_steps) {
  const auto at_start = cells_at_rest(grid, hover_shape, start);
  if (flight_steps == 0) {
    std::vector<StepRun> runs;
    for (PackedCell c : at_start) runs.push_back({c, StepRun::kBeforeStart, StepRun::kAfterArrival});
    return runs;
  }
  return builder.finish(at_start, cells_at_rest(grid, hover_shape, goal), flight_steps);
}

}  // namespace

Footprint compute_footprint(const DroneProfile& profile, const StraightLineMotion& motion, const GridSpec& grid,
                            bool with_wind) {
  Footprint fp;
  const double dt = grid.step();
  const double T = motion.duration();
  fp.flight_steps = T > 0.0 ? grid.step_ceil(T) : 0;
  const Eigen::Vector3d& u = motion.direction();
  const double elevation = std::asin(std::clamp(u.z(), -1.0, 1.0));

  RunBuilder safety, wind;
  std::vector<PackedCell> cells;
  const double slab = 0.5 * grid.cell_size();
  const std::vector<Frustum> safety_cylinders = profile.safety_shape().circumscribing_cylinders(slab);
  std::vector<Frustum> wind_cylinders;
  double wind_speed = -1.0;  // the speed wind_cylinders were made for
  for (std::int64_t k = 0; k < fp.flight_steps; ++k) {
    const double t0 = k * dt, t1 = std::min((k + 1) * dt, T);
    // Over the step the buffers stay on the flight line: the centre moves from s(t0) to s(t1) and
    // the stopping segment reaches at most s(t1) + s_stop(max speed) (stopping distance is
    // non-decreasing in speed); the wind shape is largest at the highest speed (star-shaped).
    const double v_max = motion.profile().max_speed_in(t0, t1);
    const Eigen::Vector3d a = motion.start() + u * motion.along(t0);
    const Eigen::Vector3d b = motion.start() + u * (motion.along(t1) + profile.stopping_distance(v_max, elevation));
    cells.clear();
    cells_of_swept_cylinders(grid, safety_cylinders, a, b, cells);
    safety.add_step(k, cells);
    if (with_wind) {
      if (v_max != wind_speed) {  // cruising, every step has the same shape
        wind_cylinders = profile.wind_shape(v_max).circumscribing_cylinders(slab);
        wind_speed = v_max;
      }
      cells.clear();
      cells_of_swept_cylinders(grid, wind_cylinders, a, b, cells);
      wind.add_step(k, cells);
    }
  }
  fp.safety = finish_runs(safety, grid, profile.safety_shape(), motion.start(), motion.goal(), fp.flight_steps);
  if (with_wind)
    fp.wind = finish_runs(wind, grid, profile.hover_wind_shape(), motion.start(), motion.goal(), fp.flight_steps);
  return fp;
}

Footprint compute_footprint_sampled(const DroneProfile& profile, const std::vector<Eigen::Vector3d>& positions,
                                    double sample_dt, const GridSpec& grid, bool with_wind) {
  if (positions.empty()) throw std::invalid_argument("sampled footprint: no positions");
  if (!(sample_dt > 0.0) || !std::isfinite(sample_dt))
    throw std::invalid_argument("sampled footprint: sample_dt must be positive");
  for (std::size_t k = 0; k < positions.size(); ++k)
    if (!positions[k].allFinite())
      throw std::invalid_argument("sampled footprint: sample " + std::to_string(k) + " is not finite");
  Footprint fp;
  const double dt = grid.step();
  const std::size_t segments = positions.size() - 1;
  const double T = segments * sample_dt;
  fp.flight_steps = T > 0.0 ? grid.step_ceil(T) : 0;
  RunBuilder safety, wind;
  std::vector<PackedCell> cells_s, cells_w;
  for (std::int64_t k = 0; k < fp.flight_steps; ++k) {
    cells_s.clear();
    cells_w.clear();
    // Sample intervals meeting [k dt, (k+1) dt].
    const std::size_t j0 = static_cast<std::size_t>(std::max(0.0, std::floor(k * dt / sample_dt + 1e-9)));
    const std::size_t j1 = std::min(segments, static_cast<std::size_t>(std::ceil((k + 1) * dt / sample_dt - 1e-9)));
    for (std::size_t j = j0; j < std::max(j1, j0 + 1) && j < segments; ++j) {
      const Eigen::Vector3d& a = positions[j];
      const Eigen::Vector3d& b = positions[j + 1];
      const Eigen::Vector3d v = (b - a) / sample_dt;
      const double speed = v.norm();
      const Eigen::Vector3d end = speed > 0.0 ? Eigen::Vector3d(b + v / speed * profile.stopping_distance(v)) : b;
      cells_of_swept_solid(grid, profile.safety_shape(), a, end, cells_s);
      if (with_wind) cells_of_swept_solid(grid, profile.wind_shape(speed), a, end, cells_w);
    }
    safety.add_step(k, cells_s);
    if (with_wind) wind.add_step(k, cells_w);
  }
  fp.safety = finish_runs(safety, grid, profile.safety_shape(), positions.front(), positions.back(), fp.flight_steps);
  if (with_wind)
    fp.wind = finish_runs(wind, grid, profile.hover_wind_shape(), positions.front(), positions.back(), fp.flight_steps);
  return fp;
}

}  // namespace windres
