#include "windres/grid/plan_validation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <stdexcept>
#include <string>

#include "windres/grid/formation_footprints.hpp"
#include "windres/grid/reservation_grid.hpp"

namespace windres {

void add_clash(ValidationReport& report, const Violation& v) {
  const bool entry_only = v.wind && report.mode == Compatibility::Partial;
  (entry_only ? report.wind_entries : report.violations).push_back(v);
}

void finish_report(ValidationReport& report) {
  auto by_time = [](const Violation& a, const Violation& b) {
    return a.time != b.time ? a.time < b.time : std::tie(a.drone_a, a.drone_b) < std::tie(b.drone_a, b.drone_b);
  };
  std::sort(report.violations.begin(), report.violations.end(), by_time);
  std::sort(report.wind_entries.begin(), report.wind_entries.end(), by_time);
  report.valid = report.violations.empty();
}

std::int64_t validation_horizon(const std::vector<Footprint>& footprints, const std::vector<double>& start_times,
                                const GridSpec& grid) {
  if (footprints.size() != start_times.size())
    throw std::invalid_argument("validate: " + std::to_string(start_times.size()) + " start times for " +
                                std::to_string(footprints.size()) + " drones");
  std::int64_t horizon = 0;
  for (std::size_t i = 0; i < footprints.size(); ++i) {
    if (!(start_times[i] >= 0.0) || !std::isfinite(start_times[i]))
      throw std::invalid_argument("validate: drone " + std::to_string(i) + " has start time " +
                                  std::to_string(start_times[i]) + " (must be finite and >= 0)");
    horizon = std::max(horizon, grid.step_ceil(start_times[i]) + footprints[i].flight_steps + 1);
  }
  return horizon;
}

ValidationReport validate_footprints_reference(const std::vector<Footprint>& footprints,
                                               const std::vector<double>& start_times, const GridSpec& grid,
                                               Compatibility mode) {
  const std::int64_t horizon = validation_horizon(footprints, start_times, grid);
  ValidationReport report;
  report.mode = mode;

  ReservationGrid reservations(grid);
  std::vector<ReservationResult> clashes;
  // Earliest clash per ordered (entering, other) pair and kind.
  std::map<std::tuple<int, int, bool>, Violation> first_clash;
  for (std::size_t d = 0; d < footprints.size(); ++d) {
    // A start time between steps makes a local step touch two global steps: widen conservatively.
    const std::int64_t lo = grid.step_floor(start_times[d]), hi = grid.step_ceil(start_times[d]);
    for (BufferKind kind : {BufferKind::Safety, BufferKind::Wind}) {
      for (const StepRun& run : footprints[d].runs(kind)) {
        const std::int64_t first = run.first == StepRun::kBeforeStart ? 0 : std::max<std::int64_t>(0, run.first + lo);
        const std::int64_t last = run.last == StepRun::kAfterArrival ? horizon : std::min(horizon, run.last + hi);
        if (last < first) continue;
        clashes.clear();
        const octomap::OcTreeKey key = unpack(run.cell);
        reservations.reserve(key, first, last, static_cast<std::int32_t>(d), reservation_kind(kind, mode), &clashes,
                             true);
        ++report.reservations;
        for (const ReservationResult& c : clashes) {
          // Safety vs safety is symmetric; otherwise one drone's safety tile is in the other's
          // wind tile: record (entering drone, wind owner).
          const int self = static_cast<int>(d);
          const bool wind = c.other_kind != ReservationKind::Exclusive || kind == BufferKind::Wind;
          const int owner = wind ? (c.entering == self ? c.other : self) : std::max(self, c.other);
          const int entering = wind ? c.entering : std::min(self, c.other);
          const Violation v{entering, owner, c.step * grid.step(), grid.cell_center(key), wind};
          auto [it, inserted] = first_clash.try_emplace({v.drone_a, v.drone_b, wind}, v);
          if (!inserted && v.time < it->second.time) it->second = v;
        }
      }
    }
  }
  for (const auto& [key, v] : first_clash) add_clash(report, v);
  finish_report(report);
  report.cells = reservations.cell_count();
  return report;
}

ValidationReport validate_plan(const DroneProfile& profile, const std::vector<StraightLineMotion>& motions,
                               const std::vector<double>& start_times, const GridSpec& grid, Compatibility mode) {
  return validate_footprints(compute_footprints(profile, motions, grid, true), start_times, grid, mode);
}

}  // namespace windres
