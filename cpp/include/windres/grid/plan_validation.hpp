#pragma once
// validate(plan, mode): reserve every drone's footprint tiles at its start time in one reservation
// grid and report the pairs whose buffer profiles are not compatible (paper Sec. V: "we can check
// the validity of a timed formation plan by making reservations for the drones' footprints").
#include <Eigen/Core>
#include <vector>

#include "windres/grid/compatibility.hpp"
#include "windres/grid/footprint.hpp"

namespace windres {

struct Violation {
  int drone_a = -1;  // for wind clashes: the drone whose safety buffer is in the wind
  int drone_b = -1;  // for wind clashes: the drone whose wind it is
  double time = 0.0;  // start of the first clashing step (s)
  Eigen::Vector3d place = Eigen::Vector3d::Zero();  // centre of the clashing cell
  bool wind = false;  // true: safety-in-wind; false: safety-safety
};

struct ValidationReport {
  bool valid = true;
  Compatibility mode = Compatibility::Full;
  std::vector<Violation> violations;    // one per pair (its earliest clash), sorted by time
  std::vector<Violation> wind_entries;  // partial mode: safety tiles inside another's wind tiles
  std::vector<Violation> unconfirmed;   // grid clashes that exact geometry shows never happen
  std::size_t reservations = 0;
  std::size_t cells = 0;
};

// A pair's earliest clash: a violation, or in partial mode a safety-in-wind clash is a wind entry.
void add_clash(ValidationReport& report, const Violation& v);
// Sort violations and wind entries by time and set `valid`.
void finish_report(ValidationReport& report);

// The last global step validation looks at: one step after every drone has arrived (from then on
// nothing moves). Throws for a start time that is negative or not finite, or a count mismatch.
std::int64_t validation_horizon(const std::vector<Footprint>& footprints, const std::vector<double>& start_times,
                                const GridSpec& grid);

// Every run of every footprint reserved at its drone's start time; the clashes found by sorting the
// runs of each slice of cells and sweeping them in time (grid/footprint_sweep.cpp): the slices are
// checked in parallel and each holds about slice_runs runs (0: a million), so memory does not grow
// with a reservation grid of every cell.
ValidationReport validate_footprints(const std::vector<Footprint>& footprints, const std::vector<double>& start_times,
                                     const GridSpec& grid, Compatibility mode, int threads = 0,
                                     std::size_t slice_runs = 0);

// The same report from the plain reservation grid (a hash map of cells, each a list of
// reservations checked one by one), kept as the reference the sweep is tested against.
ValidationReport validate_footprints_reference(const std::vector<Footprint>& footprints,
                                               const std::vector<double>& start_times, const GridSpec& grid,
                                               Compatibility mode);

ValidationReport validate_plan(const DroneProfile& profile, const std::vector<StraightLineMotion>& motions,
                               const std::vector<double>& start_times, const GridSpec& grid, Compatibility mode);

}  // namespace windres
