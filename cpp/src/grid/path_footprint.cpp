// Footprints of step-aligned detours from their segments' straight-line footprints.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "windres/grid/footprint.hpp"

namespace windres {

namespace {

// Segment k's runs, shifted to global steps: its hover before leaving is covered by the segment
// before it (whose hover at the waypoint lasts until this one leaves), and its hover after arriving
// lasts until the next segment leaves (the last one's lasts forever).
void shift_runs(const std::vector<StepRun>& runs, std::int64_t leave, std::int64_t next_leave, bool first, bool last,
                std::vector<StepRun>& out) {
  for (const StepRun& r : runs) {
    StepRun s = r;
    s.first = r.first == StepRun::kBeforeStart ? (first ? StepRun::kBeforeStart : leave) : r.first + leave;
    s.last = r.last == StepRun::kAfterArrival ? (last ? StepRun::kAfterArrival : next_leave - 1) : r.last + leave;
    if (s.first == StepRun::kBeforeStart || s.last == StepRun::kAfterArrival || s.first <= s.last) out.push_back(s);
  }
}

}  // namespace

Footprint compute_footprint_path(const DroneProfile& profile, const WaypointPath& path, const GridSpec& grid,
                                 bool with_wind) {
  const double dt = grid.step();
  if (!path.aligned_to(dt)) throw std::invalid_argument("path footprint: every segment must leave on a grid step");
  const auto& segments = path.segments();
  std::vector<std::int64_t> leave(segments.size() + 1);
  for (std::size_t k = 0; k < segments.size(); ++k) leave[k] = std::llround(path.segment_start(k) / dt);
  Footprint fp;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const Footprint part = compute_footprint(profile, segments[k], grid, with_wind);
    const bool last = k + 1 == segments.size();
    leave[k + 1] = last ? leave[k] + part.flight_steps : leave[k + 1];
    if (!last) leave[k + 1] = std::llround(path.segment_start(k + 1) / dt);
    shift_runs(part.safety, leave[k], leave[k + 1], k == 0, last, fp.safety);
    shift_runs(part.wind, leave[k], leave[k + 1], k == 0, last, fp.wind);
    if (last) fp.flight_steps = leave[k] + part.flight_steps;
  }
  auto by_cell = [](const StepRun& a, const StepRun& b) {
    return a.cell != b.cell ? a.cell < b.cell : a.first < b.first;
  };
  std::sort(fp.safety.begin(), fp.safety.end(), by_cell);
  std::sort(fp.wind.begin(), fp.wind.end(), by_cell);
  return fp;
}

}  // namespace windres
