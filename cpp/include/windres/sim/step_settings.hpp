#pragma once
// What every part of a simulation step derives from the scenario and the configuration once per
// run: which neighbour search runs, the radii of the pair metrics, the skin of the candidate lists
// and how far a velocity change can swing a drone's reach, the wind shape's extent, which drones
// are scripted.
#include <vector>

#include "windres/sim/downwash_model.hpp"
#include "windres/sim/simulator.hpp"

namespace windres::sim {

// Keeps rounding in the skin's distance bounds on the safe side (m).
constexpr double kSkinSlack = 1e-9;

struct StepSettings {
  StepSettings(const Scenario& scenario, const SimConfig& config, const DownwashModel& model);

  int n = 0;
  double dt = 0.0;
  bool wind = false;       // downwash on
  bool use_grid = false;   // column grid and candidate lists (else all pairs)
  bool shape = false;      // the drones have a wind shape (the wind-buffer metric)
  double shape_r = 0.0, shape_zlo = 0.0, shape_zhi = 0.0;  // its unscaled extent
  double collide_r = 0.0, collide_h = 0.0;  // bodies overlap: horizontally closer than r, vertically than h
  double collide_reach = 0.0;               // the farthest centre distance of an overlap
  double sep_r = 0.0;                       // pairs closer than this are booked by the metrics
  double skin = 0.0;                        // margin of the candidate lists (0 with all pairs)
  double cell = 0.0;                        // column width of the grid
  // How far the reach boxes can shift per unit of velocity change: a jet's wake trails v tau
  // behind (horizontal velocity, tau <= the largest lag), and the wind shape scales with
  // 1 + growth |v| (by at most its extent times growth times |dv|).
  double wake_lag = 0.0, shape_growth = 0.0;
  std::vector<char> scripted;  // 1 where drone i replays a trajectory
};

}  // namespace windres::sim
