#pragma once
// A formation plan under construction: the flight of every drone (its straight line, or a detour
// through waypoints) and their footprints, computed once and shared by the delay computation, the
// schedule search and validation.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "windres/grid/plan_validation.hpp"
#include "windres/motion/waypoint_path.hpp"
#include "windres/schedule/exact_compatibility.hpp"
#include "windres/schedule/pairwise_delays.hpp"
#include "windres/schedule/schedule_search.hpp"

namespace windres {

class Formation {
 public:
  using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

  // starts and goals: (n, 3), drone i flies from starts[i] to goals[i].
  Formation(DroneProfile profile, const Points& starts, const Points& goals, GridSpec grid, int threads = 0);

  int size() const { return static_cast<int>(motions_.size()); }
  const DroneProfile& profile() const { return profile_; }
  const GridSpec& grid() const { return grid_; }
  const std::vector<StraightLineMotion>& motions() const { return motions_; }
  const std::vector<Footprint>& footprints() const { return footprints_; }
  std::vector<double> durations() const;
  // Give drone i a new goal: its motion and footprint are recomputed (used by goal swapping).
  void set_goal(int i, const Eigen::Vector3d& goal);
  // Reserve along a sampled (e.g. predicted, deviated) trajectory instead of drone i's straight
  // line; the flight duration stays the straight line's. The exact refinement follows the samples
  // when they are taken at its interval; otherwise the drone's pairs keep the grid's delays.
  void set_sampled_trajectory(int i, const std::vector<Eigen::Vector3d>& positions, double sample_dt);
  bool sampled(int i) const { return sampled_.at(i); }
  // Fly drone i along a detour instead of its straight line; its duration becomes the path's. A
  // step-aligned path (WaypointPath::step_aligned) is reserved segment by segment, exactly as
  // straight lines are; any other is reserved along its samples every `sample_dt` (pass
  // check_interval(exact_interval) so that the exact refinement follows them too).
  void set_path(int i, const WaypointPath& path, double sample_dt);
  // Drone `next` continues the flight of drone `first` (one real drone flown in two legs, e.g. to
  // a parking spot and on): `next` leaves once `first` has arrived, never before, and the two never
  // clash with each other.
  void chain(int first, int next);
  // The exact check's interval for exact_interval on this grid (it divides the grid step).
  double check_interval(double exact_interval) const;

  // Grid delays, refined with exact geometry when exact_interval > 0; each pair under its own mode.
  DelayMatrix delays(const PairModes& modes, double exact_interval = 0.0) const;
  std::optional<std::int64_t> brute_force_delay(int i, int j, Compatibility mode) const;
  // Grid validation; with exact_interval > 0 every clash the grid reports is confirmed with exact
  // geometry and dropped (counted in unconfirmed) when the buffers never really meet.
  ValidationReport validate(const std::vector<double>& start_times, Compatibility mode,
                            double exact_interval = 0.0) const;
  Schedule schedule(const PairModes& modes, const ScheduleOptions& options) const {
    return optimize_schedule(delays(modes, options.exact_interval), durations(), grid_.step(), options);
  }

 private:
  DroneProfile profile_;
  GridSpec grid_;
  int threads_ = 0;
  std::vector<bool> sampled_;
  std::vector<std::vector<Eigen::Vector3d>> samples_;  // sampled flights (empty: the straight line)
  std::vector<double> sample_dt_;
  std::vector<double> path_duration_;  // < 0: the straight line's
  std::vector<std::optional<WaypointPath>> paths_;  // step-aligned detours
  std::vector<std::pair<int, int>> chains_;
  void apply_chains(DelayMatrix& d) const;
  void changed(int i);
  // The last refinement, reused for the pairs of drones that have not changed since (a local search
  // over one drone's path then refines only that drone's pairs).
  struct RefinementCache {
    PairModes modes;
    double interval = -1.0;
    DelayMatrix grid, refined;
    std::vector<bool> changed;
  };
  mutable std::optional<RefinementCache> cache_;
  std::vector<FlightShape> flights() const;
  std::vector<StraightLineMotion> motions_;
  std::vector<Footprint> footprints_;
};

}  // namespace windres
