#include "windres/sim/step_settings.hpp"

#include <algorithm>
#include <cmath>

namespace windres::sim {

StepSettings::StepSettings(const Scenario& sc, const SimConfig& cfg, const DownwashModel& model) {
  const DroneParams& drone = sc.drone;
  n = static_cast<int>(sc.starts.size());
  dt = cfg.dt;
  wind = cfg.wind;
  use_grid = cfg.neighbors == NeighborMode::Grid || (cfg.neighbors == NeighborMode::Auto && n > 24);
  shape = !drone.wind_shape.empty();
  if (shape) {
    shape_r = drone.wind_shape.max_radius();
    shape_zlo = drone.wind_shape.z_min();
    shape_zhi = drone.wind_shape.z_max();
  }
  collide_r = 2.0 * drone.body_radius;
  collide_h = drone.body_height;
  collide_reach = std::hypot(collide_r, collide_h);
  sep_r = std::max(cfg.separation_radius, std::max(collide_r, collide_h));
  // Grid mode keeps candidate lists (Verlet lists) built with a skin: every pair that can come
  // within reach before any drone has moved, or any source's velocity has changed, by more than
  // the skin allows (NeighborLists::needs_rebuild), so they are rebuilt only every few steps.
  skin = use_grid ? cfg.neighbor_skin : 0.0;
  cell = std::max(sep_r + skin, wind ? model.reach_radius_hover() : 0.0);
  if (wind)
    for (int k = 0; k < DownwashModel::kSlabs; ++k) wake_lag = std::max(wake_lag, model.slab(k).lag_max);
  if (shape) shape_growth = drone.wind_growth_per_speed * std::max({shape_r, std::abs(shape_zlo), std::abs(shape_zhi)});
  scripted.assign(n, 0);
  for (int i = 0; i < n; ++i)
    if (!sc.scripted.empty() && !sc.scripted[i].empty()) scripted[i] = 1;
}

}  // namespace windres::sim
