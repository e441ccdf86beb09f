#include "windres/sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "windres/sim/neighbor_grid.hpp"

namespace windres::sim {

void SimConfig::check() const {
  auto positive = [](double v, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("simulation config: ") + what + " must be finite and > 0, got " + std::to_string(v));
  };
  positive(dt, "dt");
  positive(max_time, "max_time");
  positive(goal_tolerance, "goal_tolerance");
  positive(deadlock_window, "deadlock_window");
  positive(separation_radius, "separation_radius");
  if (!(noise_std >= 0.0) || !std::isfinite(noise_std))
    throw std::invalid_argument("simulation config: noise_std must be finite and >= 0, got " + std::to_string(noise_std));
  if (!(settle_time >= 0.0) || !(record_interval >= 0.0) || !(deadlock_distance >= 0.0))
    throw std::invalid_argument("simulation config: settle_time, record_interval and deadlock_distance must be >= 0");
  positive(rejection_time_constant, "rejection_time_constant");
  if (!(rejection_reserve_horizontal >= 0.0) || !(rejection_reserve_vertical >= 0.0))
    throw std::invalid_argument("simulation config: rejection reserves must be >= 0");
  gains.check();
  downwash.check();
}

void Scenario::check() const {
  drone.check();
  const size_t n = starts.size();
  if (goals.size() != n)
    throw std::invalid_argument("scenario: " + std::to_string(goals.size()) + " goals for " + std::to_string(n) + " drones");
  if (!scripted.empty() && scripted.size() != n)
    throw std::invalid_argument("scenario: " + std::to_string(scripted.size()) + " scripted entries for " + std::to_string(n) + " drones");
  for (size_t i = 0; i < n; ++i) {
    if (!starts[i].allFinite()) throw std::invalid_argument("scenario: drone " + std::to_string(i) + " has a non-finite start");
    if (!goals[i].allFinite()) throw std::invalid_argument("scenario: drone " + std::to_string(i) + " has a non-finite goal");
  }
}

namespace {

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "frames are copied as blocks of doubles");

inline std::uint64_t pair_key(int i, int j) { return (static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint32_t>(j); }

struct OpenCollision {
  int index;
  long last_step;
};

}  // namespace

RunResult simulate(const Scenario& sc, Controller& controller, const SimConfig& cfg) {
  sc.check();
  cfg.check();
  const int n = static_cast<int>(sc.starts.size());
  const DroneParams& drone = sc.drone;
  const double dt = cfg.dt;
  const DownwashModel model(drone, cfg.downwash);

  RunResult res;
  res.n = n;
  res.dt = dt;
  res.controller = controller.name();
  res.wind_time.assign(n, 0.0);

  std::vector<Eigen::Vector3d> p = sc.starts, v(n, Eigen::Vector3d::Zero()), air(n), snapshot;
  std::vector<Eigen::Vector3d> disturbance(n, Eigen::Vector3d::Zero());  // estimated external acceleration
  const double rejection_gain = std::min(1.0, dt / cfg.rejection_time_constant);
  const bool rejection = cfg.rejection_reserve_horizontal > 0.0 || cfg.rejection_reserve_vertical > 0.0;
  std::vector<char> scripted(n, 0), in_wind(n, 0);
  for (int i = 0; i < n; ++i)
    if (!sc.scripted.empty() && !sc.scripted[i].empty()) {
      scripted[i] = 1;
      p[i] = sc.scripted[i].position(0.0);
      v[i] = sc.scripted[i].velocity(0.0);
    }
  std::vector<Command> cmds(n);
  for (int i = 0; i < n; ++i) cmds[i].position = p[i];

  const bool use_grid = cfg.neighbors == NeighborMode::Grid || (cfg.neighbors == NeighborMode::Auto && n > 24);
  const bool shape = !drone.wind_shape.empty();
  const double shape_r = shape ? drone.wind_shape.max_radius() : 0.0;
  const double shape_zlo = shape ? drone.wind_shape.z_min() : 0.0, shape_zhi = shape ? drone.wind_shape.z_max() : 0.0;
  const double collide_r = 2.0 * drone.body_radius, collide_h = drone.body_height;
  const double sep_r = std::max(cfg.separation_radius, std::max(collide_r, collide_h));
  ColumnGrid grid;
  const double cell = std::max(sep_r, cfg.wind ? model.reach_radius_hover() : 0.0);

  const long record_every = cfg.record_interval > 0.0 ? std::max(1L, std::lround(cfg.record_interval / dt)) : 1L;
  auto record = [&](double t) {
    if (!cfg.record) return;
    res.times.push_back(t);
    if (n == 0) return;
    // Eigen::Vector3d is three contiguous doubles: a frame is one block copy.
    res.positions.insert(res.positions.end(), p[0].data(), p[0].data() + 3 * static_cast<size_t>(n));
    res.velocities.insert(res.velocities.end(), v[0].data(), v[0].data() + 3 * static_cast<size_t>(n));
  };

  if (cfg.record) {
    const size_t frames = static_cast<size_t>(std::ceil(cfg.max_time / dt) / record_every) + 2;
    if (frames * n < (size_t(1) << 27)) {  // do not reserve absurd amounts for long time-outs
      res.times.reserve(frames);
      res.positions.reserve(frames * n * 3);
      res.velocities.reserve(frames * n * 3);
    }
  }
  std::mt19937_64 rng(cfg.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::unordered_map<std::uint64_t, OpenCollision> open;

  // Pair metrics at the current state (collisions, minimum separation).
  auto pair_metrics = [&](double t, long step) {
    auto visit = [&](int i, int j) {
      const Eigen::Vector3d d = p[j] - p[i];
      const double dist2 = d.squaredNorm();
      if (dist2 >= sep_r * sep_r) return;
      const double dist = std::sqrt(dist2);
      if (dist < res.min_separation ||
          (dist == res.min_separation && res.min_separation_time == t &&
           (i < res.min_separation_i || (i == res.min_separation_i && j < res.min_separation_j)))) {
        res.min_separation = dist;
        res.min_separation_i = i;
        res.min_separation_j = j;
        res.min_separation_time = t;
      }
      if (d.x() * d.x() + d.y() * d.y() < collide_r * collide_r && std::abs(d.z()) < collide_h) {
        const auto key = pair_key(i, j);
        auto it = open.find(key);
        if (it == open.end()) {
          res.collisions.push_back(Collision{i, j, t, t, dist});
          open.emplace(key, OpenCollision{static_cast<int>(res.collisions.size()) - 1, step});
        } else {
          Collision& c = res.collisions[it->second.index];
          c.t_end = t;
          c.min_distance = std::min(c.min_distance, dist);
          it->second.last_step = step;
        }
      }
    };
    if (use_grid) {
      grid.for_each_close_pair(sep_r, visit);
    } else {
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) visit(i, j);
    }
    if (!open.empty())
      for (auto it = open.begin(); it != open.end();)
        it = it->second.last_step != step ? open.erase(it) : std::next(it);
  };

  // Downwash (air velocity at every controlled drone) and wind-buffer flags at the current state.
  // Source-major: each receiver sums its sources in index order in both neighbour modes, so the
  // grid and the all-pairs reference give identical results.
  auto wind_pass = [&]() {
    std::fill(air.begin(), air.end(), Eigen::Vector3d::Zero());
    std::fill(in_wind.begin(), in_wind.end(), 0);
    if (!cfg.wind && !shape) return;
    Eigen::Vector3d slo = Eigen::Vector3d::Zero(), shi = Eigen::Vector3d::Zero();
    for (int j = 0; j < n; ++j) {
      const double speed = shape ? v[j].norm() : 0.0;
      if (shape) {
        const double scale = 1.0 + drone.wind_growth_per_speed * speed;
        slo = Eigen::Vector3d(-shape_r * scale, -shape_r * scale, shape_zlo * scale);
        shi = Eigen::Vector3d(shape_r * scale, shape_r * scale, shape_zhi * scale);
      }
      // The jet's slab boxes for this source (tighter than one box: the far wake trails far
      // behind a moving drone, the near jet does not). Everything outside them is slower than
      // the cutoff, where air_velocity is exactly zero.
      Eigen::Vector3d blo[DownwashModel::kSlabs], bhi[DownwashModel::kSlabs];
      Eigen::Vector3d ulo = slo, uhi = shi;
      if (cfg.wind) {
        for (int k = 0; k < DownwashModel::kSlabs; ++k) model.slab_box(k, v[j], blo[k], bhi[k]);
        Eigen::Vector3d jlo = blo[0], jhi = bhi[0];
        for (int k = 1; k < DownwashModel::kSlabs; ++k) {
          jlo = jlo.cwiseMin(blo[k]);
          jhi = jhi.cwiseMax(bhi[k]);
        }
        ulo = shape ? jlo.cwiseMin(slo) : jlo;
        uhi = shape ? jhi.cwiseMax(shi) : jhi;
      }
      auto visit = [&](int i) {
        if (i == j) return;
        const Eigen::Vector3d d = p[i] - p[j];
        if (cfg.wind && !scripted[i] && d.z() > blo[0].z() && d.z() <= bhi[DownwashModel::kSlabs - 1].z()) {
          int k = DownwashModel::kSlabs - 1;
          while (k > 0 && !(d.z() > blo[k].z())) --k;  // the slab of this height, (z_low, z_high]
          if (d.x() >= blo[k].x() && d.x() <= bhi[k].x() && d.y() >= blo[k].y() && d.y() <= bhi[k].y())
            air[i] += model.air_velocity(p[j], v[j], p[i]);
        }
        if (shape && !in_wind[i] && d.x() >= slo.x() && d.x() <= shi.x() && d.y() >= slo.y() && d.y() <= shi.y() &&
            d.z() >= slo.z() && d.z() <= shi.z() && drone.in_wind_buffer(d, speed))
          in_wind[i] = 1;
      };
      if (use_grid) {
        grid.for_each_in_box(p[j].x() + ulo.x(), p[j].x() + uhi.x(), p[j].y() + ulo.y(), p[j].y() + uhi.y(),
                             p[j].z() + ulo.z(), p[j].z() + uhi.z(), visit);
      } else {
        for (int i = 0; i < n; ++i) visit(i);  // the all-pairs reference: the same test for every pair
      }
    }
  };

  auto all_at_goal = [&]() {
    const double tol2 = cfg.goal_tolerance * cfg.goal_tolerance;
    for (int i = 0; i < n; ++i)
      if (!scripted[i] && (p[i] - sc.goals[i]).squaredNorm() > tol2) return false;
    return true;
  };

  const auto wall_start = std::chrono::steady_clock::now();
  const long max_steps = static_cast<long>(std::ceil(cfg.max_time / dt - 1e-9));
  const long settle_steps = static_cast<long>(std::ceil(cfg.settle_time / dt - 1e-9));
  const long window_steps = std::max(1L, static_cast<long>(std::lround(cfg.deadlock_window / dt)));
  bool in_period = false;
  long period_start = 0;
  snapshot = p;

  if (use_grid) grid.build(p, cell);
  pair_metrics(0.0, 0);
  record(0.0);
  if (all_at_goal() && controller.done(0.0)) {
    in_period = true;
    period_start = 0;
  }

  long step = 0;
  while (step < max_steps) {
    const double t = step * dt;
    const WorldState world{t, p, v, sc.goals, scripted, drone};
    controller.command(world, cmds);
    wind_pass();
    for (int i = 0; i < n; ++i) {
      if (scripted[i]) continue;
      Eigen::Vector3d a = tracking_acceleration(cmds[i], p[i], v[i], drone.limits, cfg.gains, dt);
      Eigen::Vector3d external = Eigen::Vector3d::Zero();
      if (cfg.wind) external += model.push(air[i]);
      if (cfg.noise_std > 0.0) external += cfg.noise_std * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      if (rejection) a -= clamp_split(disturbance[i], cfg.rejection_reserve_horizontal, cfg.rejection_reserve_vertical);
      a += external;
      if (rejection) disturbance[i] += rejection_gain * (external - disturbance[i]);
      v[i] += a * dt;
      p[i] += v[i] * dt;
      if (in_wind[i]) res.wind_time[i] += dt;
    }
    ++step;
    const double t1 = step * dt;
    for (int i = 0; i < n; ++i)
      if (scripted[i]) {
        if (in_wind[i]) res.wind_time[i] += dt;
        p[i] = sc.scripted[i].position(t1);
        v[i] = sc.scripted[i].velocity(t1);
      }
    for (int i = 0; i < n; ++i)
      if (!p[i].allFinite()) throw std::runtime_error("simulation diverged: drone " + std::to_string(i) + " at t = " + std::to_string(t1));
    if (use_grid) grid.build(p, cell);
    pair_metrics(t1, step);
    if (step % record_every == 0) record(t1);

    if (controller.done(t1) && all_at_goal()) {
      if (!in_period) {
        in_period = true;
        period_start = step;
      }
    } else {
      in_period = false;
    }
    if (in_period && cfg.stop_when_done && step - period_start >= settle_steps) break;
    if (controller.reactive() && step % window_steps == 0) {
      double moved = 0.0;
      for (int i = 0; i < n; ++i)
        if (!scripted[i]) moved = std::max(moved, (p[i] - snapshot[i]).norm());
      if (moved < cfg.deadlock_distance && !in_period && !all_at_goal()) {
        res.deadlock = true;
        res.deadlock_time = t1;
        break;
      }
      snapshot = p;
    }
  }
  // Deterministic order whatever the neighbour search: by start time, then pair.
  std::sort(res.collisions.begin(), res.collisions.end(), [](const Collision& a, const Collision& b) {
    return a.t_begin != b.t_begin ? a.t_begin < b.t_begin : (a.i != b.i ? a.i < b.i : a.j < b.j);
  });
  res.steps = step;
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  res.end_time = step * dt;
  if (cfg.record && (res.times.empty() || res.times.back() < res.end_time - 1e-12)) record(res.end_time);
  if (in_period) {
    res.reached = true;
    res.makespan = period_start * dt;
  } else if (!res.deadlock) {
    res.timed_out = true;
  }
  return res;
}

}  // namespace windres::sim
