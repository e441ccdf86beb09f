#include "windres/sim/simulator.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_map>

#include "windres/sim/hand_over.hpp"
#include "windres/sim/neighbor_grid.hpp"
#include "windres/sim/worker_team.hpp"

#if defined(__GNUC__)
#define WINDRES_ALWAYS_INLINE __attribute__((always_inline))
#else
#define WINDRES_ALWAYS_INLINE
#endif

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
  if (!(neighbor_skin >= 0.0) || !std::isfinite(neighbor_skin))
    throw std::invalid_argument("simulation config: neighbor_skin must be finite and >= 0, got " + std::to_string(neighbor_skin));
  if (threads < 0) throw std::invalid_argument("simulation config: threads must be >= 0 (0: automatic), got " + std::to_string(threads));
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

// Keeps rounding in the skin's distance bounds on the safe side (m).
constexpr double kSkinSlack = 1e-9;

// The calling thread's own work in a step (booking, recording, the stopping rules) as a fraction
// of the whole step's: it is given that much less of the swarm (set from the measured waits at the
// meetings; 4 % measured best, docs/simulator.md section 6).
constexpr double kCallerWork = 0.04;

inline std::uint64_t pair_key(int i, int j) { return (static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint32_t>(j); }

struct OpenCollision {
  int index;
  long last_step;
};

// A pair that may come within the separation radius before the lists are rebuilt, with its
// distance at the build.
struct NearPair {
  int i, j;
  double built_distance;
};

struct ClosePair {
  int i, j;
  double dist;
  bool collide;  // bodies overlap
};

// How far drones moved and how much their velocities changed since the last build of the
// neighbour lists (what decides the next build): maxima, so shares found by different members
// combine exactly.
struct Drift {
  double moved = 0.0;   // largest displacement along an axis
  double moved2 = 0.0;  // largest squared displacement
  double turned = 0.0;  // largest change of a horizontal velocity component
  double sped = 0.0;    // largest squared velocity change (scales the wind shapes)
  void add(const Eigen::Vector3d& dp, const Eigen::Vector3d& dv) {
    moved = std::max(moved, dp.cwiseAbs().maxCoeff());
    moved2 = std::max(moved2, dp.squaredNorm());
    turned = std::max({turned, std::abs(dv.x()), std::abs(dv.y())});
    sped = std::max(sped, dv.squaredNorm());
  }
  void merge(const Drift& o) {
    moved = std::max(moved, o.moved);
    moved2 = std::max(moved2, o.moved2);
    turned = std::max(turned, o.turned);
    sped = std::max(sped, o.sped);
  }
};

// The boxes, relative to a source, outside which it neither pushes nor has in its wind buffer:
// the jet's slab boxes (tighter than one box: the far wake trails far behind a moving drone, the
// near jet does not; outside them the jet is slower than the cutoff, where air_velocity is exactly
// zero), the scaled wind shape's box, and their union.
struct SourceReach {
  Eigen::Vector3d blo[DownwashModel::kSlabs], bhi[DownwashModel::kSlabs];
  Eigen::Vector3d slo, shi, ulo, uhi;
};

// One member's view of the swarm: a full replica of the state, its grid, its share of the step's
// results, and its outboxes; on cache lines of its own. A member owns the drones in `own` for the
// whole run (interleaved with the others': their wind, wind-buffer time, disturbance estimate and
// integration) and the close pairs whose home grid cell lies in [bounds[m], bounds[m+1]).
struct alignas(64) Replica {
  std::vector<Eigen::Vector3d> p, v;
  std::vector<Eigen::Vector3d> disturbance;  // of its own drones (nobody else needs it)
  std::vector<long> wind_steps;              // steps each own drone spent in a wind buffer
  ColumnGrid grid;
  std::vector<int> own;  // its drones, in index order
  std::vector<int> bounds;
  std::vector<double> air;           // vertical air velocity by drone, this step (jets blow down)
  std::vector<Command> cmds;         // its own drones', from an independent controller
  std::exception_ptr cmds_error;     // what asking for them threw (raised when they are used)
  std::vector<ClosePair> close[2];  // this step's close pairs, by the step's parity
  // Next positions and velocities of its own drones (own[k] at k), handed to the others at
  // the end of each step; the two parities alternate between steps, so one is read while the next
  // is written.
  std::vector<HandOver> out[2];
  // The drift of the scripted drones in this step (every member sets those itself; that of its
  // controlled drones it publishes at the meeting).
  Drift scripted_drift;
  // Candidate lists (grid mode), rebuilt with the grid whenever the skin is used up, by receiver:
  // for its k-th own drone the sources whose jet may push it, jet_sources[jet_begin[k] ..
  // jet_begin[k+1]), and those whose wind shape may hold it (shape_begin, shape_sources), each in
  // source index order; and the pairs that may come closer than the separation radius.
  std::vector<int> jet_begin, jet_sources, shape_begin, shape_sources;
  std::vector<SourceReach> reach;  // of every source, at the build
  std::vector<double> speed;  // |v| of every drone, this step (scales its wind shape; with v)
  std::vector<NearPair> near_pairs;
  size_t near_live = 0;  // the first near_live of them may pass the pair cut before the next build
  // The state at the last build (the reference of the skin), the largest distance a drone has
  // moved since, and the builds so far (every member decides alike, on identical replicas).
  std::vector<Eigen::Vector3d> built_p, built_v;
  double moved_far = 0.0;
  long builds = 0;
};

}  // namespace

RunResult simulate(const Scenario& sc, Controller& controller, const SimConfig& cfg) {
  sc.check();
  cfg.check();
  const int n = static_cast<int>(sc.starts.size());
  const DroneParams& drone = sc.drone;
  const double dt = cfg.dt;
  const DownwashModel model(drone, cfg.downwash);

  // What the calling thread writes every step lives on cache lines of its own: the other members
  // read the run's settings (locals of this function) all the time, and a line that one core
  // writes and another reads costs a transfer each time (bench/bench_worker_team.cpp).
  struct alignas(64) Booked {
    RunResult res;
  };
  // Whether every controlled drone has been at its goal since period_start (the stopping rule).
  struct Settling {
    bool in_period = false;
    long period_start = 0;
  };
  struct alignas(64) Progress {
    long step = 0;
    long orders = 0;  // given so far
    Settling settling;
  };
  Booked booked;
  Progress progress;
  RunResult& res = booked.res;
  res.n = n;
  res.dt = dt;
  res.controller = controller.name();
  res.wind_time.assign(n, 0.0);

  std::vector<Eigen::Vector3d> starts = sc.starts, start_velocities(n, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> noise(cfg.noise_std > 0.0 ? n : 0, Eigen::Vector3d::Zero());
  const double rejection_gain = std::min(1.0, dt / cfg.rejection_time_constant);
  const bool rejection = cfg.rejection_reserve_horizontal > 0.0 || cfg.rejection_reserve_vertical > 0.0;
  std::vector<char> scripted(n, 0);
  for (int i = 0; i < n; ++i)
    if (!sc.scripted.empty() && !sc.scripted[i].empty()) {
      scripted[i] = 1;
      starts[i] = sc.scripted[i].position(0.0);
      start_velocities[i] = sc.scripted[i].velocity(0.0);
    }

  const bool use_grid = cfg.neighbors == NeighborMode::Grid || (cfg.neighbors == NeighborMode::Auto && n > 24);
  const bool shape = !drone.wind_shape.empty();
  const double shape_r = shape ? drone.wind_shape.max_radius() : 0.0;
  const double shape_zlo = shape ? drone.wind_shape.z_min() : 0.0, shape_zhi = shape ? drone.wind_shape.z_max() : 0.0;
  const double collide_r = 2.0 * drone.body_radius, collide_h = drone.body_height;
  const double sep_r = std::max(cfg.separation_radius, std::max(collide_r, collide_h));
  // Grid mode keeps candidate lists (Verlet lists) built with a skin: every pair that can come
  // within reach before any drone has moved, or any source's velocity has changed, by more than
  // the skin allows (see `decide_rebuild`), so the grid and the lists are rebuilt only every few
  // steps.
  const double skin = use_grid ? cfg.neighbor_skin : 0.0;
  const double cell = std::max(sep_r + skin, cfg.wind ? model.reach_radius_hover() : 0.0);
  // How far the reach boxes can shift per unit of velocity change: a jet's wake trails v tau
  // behind (horizontal velocity, tau <= the largest lag), and the wind shape scales with
  // 1 + growth |v| (by at most its extent times growth times |dv|).
  double wake_lag = 0.0, shape_growth = 0.0;
  if (cfg.wind)
    for (int k = 0; k < DownwashModel::kSlabs; ++k) wake_lag = std::max(wake_lag, model.slab(k).lag_max);
  if (shape) shape_growth = drone.wind_growth_per_speed * std::max({shape_r, std::abs(shape_zlo), std::abs(shape_zhi)});

  // The team shares every step by receiver. Each member keeps a replica of the whole state and
  // its own neighbour grid (built from identical data, so identical), owns interleaved drones and
  // the close pairs whose home cell it owns (all pairs: rows [rows[m], rows[m+1]) of the pair
  // triangle). In a step each member computes the wind at its own drones and integrates them,
  // hands their next state to the others in slots of one cache line each, written with streaming
  // stores (hand_over.hpp), and copies the others' slots once all have arrived: one meeting per
  // step, and a member reads only its own memory plus the others' slots, front to back (state
  // written on one core and read at random on another costs a cache-line transfer per drone,
  // 150-220 ns here: bench/bench_worker_team.cpp).
  // Every drone sums its sources in index order and every pair is seen once, so the result does
  // not depend on the number of threads.
  WorkerTeam team(WorkerTeam::choose(cfg.threads, n));
  const int members = team.size();
  std::vector<int> rows(members + 1, 0);
  for (int m = 0; m <= members; ++m) {
    const double share = static_cast<double>(m) / members;
    // Rows [0, r) of the triangle hold r (2n - r - 1) / 2 pairs: r for about that share of them.
    rows[m] = m == members ? n : static_cast<int>(std::lround(n - 0.5 - std::sqrt((n - 0.5) * (n - 0.5) * (1.0 - share))));
    rows[m] = std::clamp(rows[m], m == 0 ? 0 : rows[m - 1], n);
  }
  std::vector<Replica> replicas(members);
  {
    // The drones are dealt out interleaved, so that each member gets a like share of every region
    // of the formation (receivers below others take far more wind work), member 0 fewer: it also
    // books, records and applies the stopping rules while the others work (about as much as
    // kCallerWork of the drones take). Which member integrates a drone does not change the result.
    std::vector<double> share(members, (1.0 + kCallerWork) / members);
    share[0] = std::max(0.0, share[0] - kCallerWork);
    std::vector<long> dealt(members, 0);
    for (int i = 0; i < n; ++i) {  // to the member furthest below its share so far
      int to = 0;
      for (int m = 1; m < members; ++m)
        if (share[m] * (i + 1) - dealt[m] > share[to] * (i + 1) - dealt[to]) to = m;
      ++dealt[to];
      replicas[to].own.push_back(i);
    }
  }
  for (int m = 0; m < members; ++m) {
    Replica& r = replicas[m];
    r.p = starts;
    r.v = start_velocities;
    r.disturbance.assign(n, Eigen::Vector3d::Zero());  // estimated external acceleration
    r.wind_steps.assign(n, 0);
    r.bounds.assign(members + 1, 0);
    r.air.assign(n, 0.0);
    if (controller.independent()) r.cmds.resize(n);
    if (shape)
      for (const Eigen::Vector3d& u : r.v) r.speed.push_back(u.norm());
    if (members > 1)
      for (int k = 0; k < 2; ++k) r.out[k].resize(r.own.size());
  }
  // Member 0 runs on the calling thread; its replica is the state the controller, the recording
  // and the stopping rules see.
  const std::vector<Eigen::Vector3d>& p = replicas[0].p;
  const std::vector<Eigen::Vector3d>& v = replicas[0].v;
  std::vector<Eigen::Vector3d> snapshot;
  // Commands and noise of the step (written on the calling thread before it gives the order).
  std::vector<Command> cmds(n);
  for (int i = 0; i < n; ++i) cmds[i].position = p[i];
  auto partition = [&](Replica& r) {
    r.grid.build(r.p, cell);  // positions as of this build: the reference of the skin
    r.grid.split(members, r.bounds);
  };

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

  auto source_reach = [&](const Eigen::Vector3d& uj, SourceReach& s) {
    s.slo = s.shi = Eigen::Vector3d::Zero();
    if (shape) {
      const double scale = 1.0 + drone.wind_growth_per_speed * uj.norm();
      s.slo = Eigen::Vector3d(-shape_r * scale, -shape_r * scale, shape_zlo * scale);
      s.shi = Eigen::Vector3d(shape_r * scale, shape_r * scale, shape_zhi * scale);
    }
    s.ulo = s.slo;
    s.uhi = s.shi;
    if (cfg.wind) {
      for (int k = 0; k < DownwashModel::kSlabs; ++k) model.slab_box(k, uj, s.blo[k], s.bhi[k]);
      Eigen::Vector3d jlo = s.blo[0], jhi = s.bhi[0];
      for (int k = 1; k < DownwashModel::kSlabs; ++k) {
        jlo = jlo.cwiseMin(s.blo[k]);
        jhi = jhi.cwiseMax(s.bhi[k]);
      }
      s.ulo = shape ? jlo.cwiseMin(s.slo) : jlo;
      s.uhi = shape ? jhi.cwiseMax(s.shi) : jhi;
    }
  };
  const bool wind_or_shape = cfg.wind || shape;

  // The candidate lists of member m from its freshly built grid: for each own drone the sources
  // within the skin of one of whose slab boxes it lies (pushed drones only), and those within the
  // skin of whose wind-shape box it lies, in source index order; and the owned pairs within
  // sep_r + skin on every axis. Each member searches around its own drones only: the sources that
  // can reach a drone lie in the union of all sources' reach boxes, mirrored, around it.
  auto near_box = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& d) {
    return ((d - hi).array() <= skin).all() && ((lo - d).array() <= skin).all();
  };
  // Appends the sources found for one receiver in index order (the order in which its wind is
  // summed); a receiver has a handful.
  auto sort_tail = [](std::vector<int>& list, size_t from) {
    for (size_t a = from + 1; a < list.size(); ++a)
      for (size_t b = a; b > from && list[b - 1] > list[b]; --b) std::swap(list[b - 1], list[b]);
  };
  auto build_lists = [&](Replica& r, int m) {
    r.near_pairs.clear();
    r.grid.for_each_close_pair(sep_r + skin, r.bounds[m], r.bounds[m + 1],
                               [&](int i, int j) { r.near_pairs.push_back(NearPair{i, j, (r.p[j] - r.p[i]).norm()}); });
    r.jet_begin.assign(1, 0);
    r.shape_begin.assign(1, 0);
    r.jet_sources.clear();
    r.shape_sources.clear();
    const bool search = wind_or_shape;
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // union of the reach boxes
    if (search) {
      r.reach.resize(n);
      for (int j = 0; j < n; ++j) {
        SourceReach& s = r.reach[j];
        for (int k = 0; k < DownwashModel::kSlabs; ++k) s.blo[k] = s.bhi[k] = Eigen::Vector3d::Zero();  // unset with the wind off
        source_reach(r.v[j], s);
        lo = j == 0 ? s.ulo : lo.cwiseMin(s.ulo);
        hi = j == 0 ? s.uhi : hi.cwiseMax(s.uhi);
      }
      // The grid keeps the drones inside a query box exactly, but the box's corners are rounded:
      // widen it by far more than that, near_box() decides.
      lo.array() -= skin + kSkinSlack;
      hi.array() += skin + kSkinSlack;
    }
    for (int i : r.own) {
      if (search) {
        const Eigen::Vector3d& qi = r.p[i];
        const size_t jets_from = r.jet_sources.size(), shapes_from = r.shape_sources.size();
        const bool pushed = cfg.wind && !scripted[i];
        r.grid.for_each_in_box(qi.x() - hi.x(), qi.x() - lo.x(), qi.y() - hi.y(), qi.y() - lo.y(), qi.z() - hi.z(),
                               qi.z() - lo.z(), [&](int j) {
                                 if (j == i) return;
                                 const SourceReach& s = r.reach[j];
                                 const Eigen::Vector3d d = qi - r.p[j];
                                 if (pushed)
                                   for (int k = 0; k < DownwashModel::kSlabs; ++k)
                                     if (near_box(s.blo[k], s.bhi[k], d)) {
                                       r.jet_sources.push_back(j);
                                       break;
                                     }
                                 if (shape && near_box(s.slo, s.shi, d)) r.shape_sources.push_back(j);
                               });
        sort_tail(r.jet_sources, jets_from);
        sort_tail(r.shape_sources, shapes_from);
      }
      r.jet_begin.push_back(static_cast<int>(r.jet_sources.size()));
      r.shape_begin.push_back(static_cast<int>(r.shape_sources.size()));
    }
  };

  // Pair metrics at the current state (collisions, minimum separation): the members collect the
  // pairs closer than sep_r, then they are booked in one thread (the outcome does not depend on
  // the order: ties in distance go to the smaller pair). Grid mode skips the listed pairs that
  // were farther than `cut` apart at the build: they cannot be closer than the smallest
  // separation so far nor collide (see `pair_cut`).
  auto collect_pairs = [&](Replica& r, int m, int parity, double cut) {
    auto& out = r.close[parity];
    out.clear();
    const auto& q = r.p;
    auto visit = [&](int i, int j) WINDRES_ALWAYS_INLINE {
      const Eigen::Vector3d d = q[j] - q[i];
      const double dist2 = d.squaredNorm();
      if (dist2 >= sep_r * sep_r) return;
      const bool collide = d.x() * d.x() + d.y() * d.y() < collide_r * collide_r && std::abs(d.z()) < collide_h;
      out.push_back(ClosePair{i, j, std::sqrt(dist2), collide});
    };
    if (use_grid) {
      for (size_t k = 0; k < r.near_live; ++k) {
        const NearPair& np = r.near_pairs[k];
        if (!(np.built_distance > cut)) visit(np.i, np.j);
      }
    } else {
      for (int i = rows[m]; i < rows[m + 1]; ++i)
        for (int j = i + 1; j < n; ++j) visit(i, j);
    }
  };
  auto book_pairs = [&](double t, long step) {
    for (const Replica& r : replicas)
      for (const ClosePair& c : r.close[step & 1]) {
        if (c.dist < res.min_separation ||
            (c.dist == res.min_separation && res.min_separation_time == t &&
             (c.i < res.min_separation_i || (c.i == res.min_separation_i && c.j < res.min_separation_j)))) {
          res.min_separation = c.dist;
          res.min_separation_i = c.i;
          res.min_separation_j = c.j;
          res.min_separation_time = t;
        }
        if (!c.collide) continue;
        const auto key = pair_key(c.i, c.j);
        auto it = open.find(key);
        if (it == open.end()) {
          res.collisions.push_back(Collision{c.i, c.j, t, t, c.dist});
          open.emplace(key, OpenCollision{static_cast<int>(res.collisions.size()) - 1, step});
        } else {
          Collision& col = res.collisions[it->second.index];
          col.t_end = t;
          col.min_distance = std::min(col.min_distance, c.dist);
          it->second.last_step = step;
        }
      }
    if (!open.empty())
      for (auto it = open.begin(); it != open.end();)
        it = it->second.last_step != step ? open.erase(it) : std::next(it);
  };

  // Downwash (vertical air velocity at every controlled drone) and wind-buffer time at the current
  // state, for the drones member m owns. Receiver-major: each receiver sums its sources in index
  // order in both neighbour modes (the all-pairs reference visits every other drone; a jet that
  // does not reach gives exactly zero), so both modes give identical results.
  auto wind_pass = [&](Replica& r) {
    const auto& q = r.p;
    const auto& u = r.v;
    // Whether receiver i (offset d from source j) is in j's wind buffer: its scaled box first.
    auto in_shape = [&](int j, const Eigen::Vector3d& d) WINDRES_ALWAYS_INLINE {
      const double scale = 1.0 + drone.wind_growth_per_speed * r.speed[j];
      const double rad = shape_r * scale;
      return d.x() >= -rad && d.x() <= rad && d.y() >= -rad && d.y() <= rad && d.z() >= shape_zlo * scale &&
             d.z() <= shape_zhi * scale && drone.in_wind_buffer(d, r.speed[j]);
    };
    for (size_t slot = 0; slot < r.own.size(); ++slot) {
      const int i = r.own[slot];
      const Eigen::Vector3d& qi = q[i];
      double air = 0.0;
      bool windy = false;
      if (use_grid) {
        if (cfg.wind)  // the lists hold no sources for scripted drones
          for (int c = r.jet_begin[slot]; c < r.jet_begin[slot + 1]; ++c) {
            const int j = r.jet_sources[c];
            air += model.air_z(q[j], u[j], qi);
          }
        if (shape)
          for (int c = r.shape_begin[slot]; c < r.shape_begin[slot + 1] && !windy; ++c) {
            const int j = r.shape_sources[c];
            windy = in_shape(j, qi - q[j]);
          }
      } else {  // the all-pairs reference (each jet's reach box first: outside it the jet is zero)
        if (cfg.wind && !scripted[i])
          for (int j = 0; j < n; ++j)
            if (j != i && model.in_reach(qi - q[j], u[j])) air += model.air_z(q[j], u[j], qi);
        if (shape)
          for (int j = 0; j < n && !windy; ++j)
            if (j != i) windy = in_shape(j, qi - q[j]);
      }
      r.air[i] = air;
      if (windy) ++r.wind_steps[i];
    }
  };

  // What member m publishes at each meeting, on cache lines of its own: how many orders it has
  // done, and by the step's parity the drift of its drones and the first of them that diverged.
  // The others read a parity's values before they arrive at the next meeting, and m writes them
  // again only after that one.
  struct alignas(64) Arrival {
    std::atomic<long> value{0};
    int diverged[2] = {-1, -1};
    Drift drift[2];
  };
  std::vector<Arrival> arrived(members);
  // The first drone whose position stopped being finite in the step of this parity, whoever
  // integrated it (-1: none); read after the meeting.
  auto first_diverged = [&](int parity) {
    int first = -1;
    for (const Arrival& a : arrived) {
      const int i = a.diverged[parity];
      if (i >= 0 && (first < 0 || i < first)) first = i;
    }
    return first;
  };

  // Trackers give each member the commands of its own drones (from the second step on: the first
  // call, command(), checks the drone count); other controllers command the whole swarm on the
  // calling thread.
  const bool independent = controller.independent();
  // Then, unless noise is drawn (on the calling thread, in drone order) or the controller reacts
  // (deadlock detection), the other members need nothing from the calling thread after the first
  // step's commands: they pace themselves, and the calling thread gives no orders after the first.
  const bool self_paced = independent && !controller.reactive() && !(cfg.noise_std > 0.0);

  // Trackers' commands for the member's drones at step `step`, asked for at the end of the step
  // before, while the member waits for the others (they depend on the time only). An error waits
  // until the step is taken.
  auto prepare_commands = [&](Replica& r, long step) {
    try {
      controller.command_drones(step * dt, r.own, r.cmds);
      r.cmds_error = nullptr;
    } catch (...) {
      r.cmds_error = std::current_exception();
    }
  };

  // One step of the controlled drones member m owns, in place in its replica (a drone's step
  // reads only its own state), and into its outbox of this parity; with their drift since the last
  // build (grid mode) and the first of them whose position is no longer finite (-1: none).
  auto integrate = [&](Replica& r, int m, int parity, long step) {
    const bool own_commands = independent && step > 0;
    if (own_commands && r.cmds_error) std::rethrow_exception(r.cmds_error);
    const std::vector<Command>& given = own_commands ? r.cmds : cmds;
    Drift drift;  // kept in registers (r's arrays are written in the loop)
    int diverged = -1;
    for (size_t slot = 0; slot < r.own.size(); ++slot) {
      const int i = r.own[slot];
      if (scripted[i]) continue;  // set by the script afterwards
      const Command* cmd = &given[i];
      const Eigen::Vector3d pi = r.p[i];
      const Eigen::Vector3d vi = r.v[i];
      const Eigen::Vector3d di = r.disturbance[i];
      Eigen::Vector3d a = tracking_acceleration(*cmd, pi, vi, drone.limits, cfg.gains, dt);
      Eigen::Vector3d external = Eigen::Vector3d::Zero();
      if (cfg.wind) external += model.push(Eigen::Vector3d(0.0, 0.0, r.air[i]));
      if (cfg.noise_std > 0.0) external += noise[i];
      if (rejection) a -= clamp_split(di, cfg.rejection_reserve_horizontal, cfg.rejection_reserve_vertical);
      a += external;
      if (rejection) r.disturbance[i] = di + rejection_gain * (external - di);  // only its owner reads it
      const Eigen::Vector3d v_next = vi + a * dt;
      const Eigen::Vector3d p_next = pi + v_next * dt;
      r.p[i] = p_next;
      r.v[i] = v_next;
      const double speed = shape ? v_next.norm() : 0.0;
      if (shape) r.speed[i] = speed;
      if (members > 1) r.out[parity][slot].write(p_next, v_next, speed);
      if (use_grid) drift.add(p_next - r.built_p[i], v_next - r.built_v[i]);
      if (diverged < 0 && !p_next.allFinite()) diverged = i;
    }
    Arrival& mine = arrived[m];
    mine.drift[parity] = drift;
    mine.diverged[parity] = diverged;
  };
  // After the hand-over: the others' drones from their outboxes, and the scripted drones at t + dt
  // (with their drift).
  auto catch_up = [&](Replica& r, int m, int parity, long step) {
    if (members > 1)
      for (int o = 0; o < members; ++o) {
        if (o == m) continue;
        const std::vector<HandOver>& box = replicas[o].out[parity];
        const std::vector<int>& theirs = replicas[o].own;
        for (size_t k = 0; k < box.size(); ++k) {
          const int i = theirs[k];
          r.p[i] = box[k].position();
          r.v[i] = box[k].velocity();
          if (shape) r.speed[i] = box[k].speed;
        }
      }
    const double t1 = (step + 1) * dt;
    r.scripted_drift = Drift{};
    for (int i = 0; i < n; ++i)
      if (scripted[i]) {
        r.p[i] = sc.scripted[i].position(t1);
        r.v[i] = sc.scripted[i].velocity(t1);
        if (shape) r.speed[i] = r.v[i].norm();
        if (use_grid) r.scripted_drift.add(r.p[i] - r.built_p[i], r.v[i] - r.built_v[i]);
      }
  };

  // Decides, at the start of a member's share of step `step`, whether it rebuilds its grid and
  // lists: when the skin may be used up, i.e. twice the largest displacement (per axis) since the
  // last build plus the reach boxes' shift from the largest velocity change could exceed it. It
  // also bounds how far each drone moved since the build (the Euclidean distance: moved_far). The
  // drift of the last step's state comes from the members that integrated it (as published at the
  // meeting) and from the scripts.
  auto decide_rebuild = [&](Replica& r, long step) {
    bool rebuild = true;
    r.moved_far = 0.0;
    if (!r.built_p.empty()) {
      Drift d = r.scripted_drift;
      const int parity = static_cast<int>((step - 1) & 1);  // built at step 0: step >= 1 here
      for (const Arrival& a : arrived) d.merge(a.drift[parity]);
      const double shift = std::max(wake_lag * d.turned, shape_growth * std::sqrt(d.sped));
      rebuild = !(2.0 * d.moved + shift < skin - kSkinSlack);
      if (!rebuild) r.moved_far = std::sqrt(d.moved2);
    }
    if (rebuild) {
      ++r.builds;
      r.built_p = r.p;
      r.built_v = r.v;
    }
    return rebuild;
  };

  // Listed pairs that were farther apart at the build than this have no effect on this step's pair
  // metrics: they are now farther apart than 2 moved_far less, hence than both the smallest
  // separation so far (capped at the separation radius: farther pairs are not booked; a pair at
  // exactly that distance may still tie) and the body-overlap distance (a collision needs a
  // horizontal distance < collide_r and a vertical one < collide_h).
  const double collide_reach = std::hypot(collide_r, collide_h);
  auto pair_cut = [&](const Replica& r, double min_separation) {
    return std::max(std::min(min_separation, sep_r), collide_reach) + 2.0 * r.moved_far + kSkinSlack;
  };
  // Until the next build the cut stays below this: the smallest separation a member is given only
  // decreases, and moved_far < sqrt(3) skin / 2 (the rebuild rule keeps each drone's displacement
  // along every axis below skin / 2). A build moves the listed pairs beyond it to the back of the
  // list, where collect_pairs does not look.
  auto sort_out_far_pairs = [&](Replica& r, double min_separation) {
    const double bound = std::max(std::min(min_separation, sep_r), collide_reach) + std::sqrt(3.0) * skin + 2.0 * kSkinSlack;
    const auto far = std::partition(r.near_pairs.begin(), r.near_pairs.end(),
                                    [&](const NearPair& np) { return !(np.built_distance > bound); });
    r.near_live = static_cast<size_t>(far - r.near_pairs.begin());
  };

  // The calling thread (member 0) runs the simulation; each member carries out one order per step:
  // rebuild the grid and lists if the skin is used up (each member decides alike), collect the
  // pair metrics, and (advance) compute the wind and the next state of its own drones, then meet
  // and catch up; the last order only collects. The calling thread gives the orders, numbered
  // (self-paced members take only the first and then give themselves the same ones): a member
  // reads one after `published` passes its number and raises its `arrived` count when it has done
  // its share. Order k + 1 is written only when every member has arrived at k, i.e. has read
  // order k.
  struct Order {
    double t = 0.0;
    long step = 0;
    bool advance = false, stop = false;
    double min_separation = std::numeric_limits<double>::infinity();  // booked so far
  };
  // What the members poll, on a cache line of its own (the calling thread writes it once per
  // order): the order, how many orders were given, and whether a member threw (the others then
  // return at their next wait).
  struct alignas(64) Orders {
    Order order;
    std::atomic<long> published{0};
    std::atomic<bool> failed{false};
  };
  Orders orders_line;
  // The smallest separation booked so far, for self-paced members (on a line of its own).
  struct alignas(64) SharedValue {
    std::atomic<double> value{std::numeric_limits<double>::infinity()};
  };
  SharedValue booked_min_separation;
  Order& order = orders_line.order;
  std::atomic<long>& published = orders_line.published;
  std::atomic<bool>& failed = orders_line.failed;
  std::mutex error_mutex;
  std::exception_ptr error;
  // Waits until c reaches target (spinning: a share of a step lasts microseconds), or until a
  // member failed.
  auto await = [&](const std::atomic<long>& c, long target) {
    for (unsigned k = 1; c.load(std::memory_order_acquire) < target; ++k) {
      if (failed.load(std::memory_order_relaxed)) return false;
      if ((k & 1023) == 0) std::this_thread::yield();  // more members than cores: let the others run
      else cpu_relax();
    }
    return true;
  };
  // Member m's share of order k, then the meeting; false if another member failed.
  auto do_share = [&](Replica& r, int m, const Order& o, long k) {
    if (use_grid && decide_rebuild(r, o.step)) {
      partition(r);
      build_lists(r, m);
      sort_out_far_pairs(r, o.min_separation);
    }
    collect_pairs(r, m, static_cast<int>(o.step & 1), pair_cut(r, o.min_separation));
    if (o.advance) {
      wind_pass(r);
      integrate(r, m, static_cast<int>(o.step & 1), o.step);
    }
    publish_hand_overs();
    arrived[m].value.store(k + 1, std::memory_order_release);
    if (o.advance && independent) prepare_commands(r, o.step + 1);  // while the others arrive
    for (int other = 0; other < members; ++other)
      if (other != m && !await(arrived[other].value, k + 1)) return false;
    return true;
  };
  auto fail = [&]() {
    std::lock_guard<std::mutex> lock(error_mutex);
    if (!error) error = std::current_exception();
    failed.store(true, std::memory_order_relaxed);
  };
  auto follow_orders = [&](int m) {
    Replica& r = replicas[m];
    try {
      for (long k = 0;; ++k) {
        if (!await(published, k + 1)) return;
        const Order o = order;
        if (o.stop) return;
        if (!do_share(r, m, o, k)) return;
        if (o.advance) catch_up(r, m, static_cast<int>(o.step & 1), o.step);
      }
    } catch (...) {
      fail();
    }
  };
  long& orders = progress.orders;
  auto give = [&](const Order& o) {
    order = o;
    published.store(orders + 1, std::memory_order_release);
    return orders++;
  };

  auto all_at_goal = [&](const std::vector<Eigen::Vector3d>& q) {
    const double tol2 = cfg.goal_tolerance * cfg.goal_tolerance;
    for (int i = 0; i < n; ++i)
      if (!scripted[i] && (q[i] - sc.goals[i]).squaredNorm() > tol2) return false;
    return true;
  };

  const auto wall_start = std::chrono::steady_clock::now();
  const long max_steps = static_cast<long>(std::ceil(cfg.max_time / dt - 1e-9));
  const long settle_steps = static_cast<long>(std::ceil(cfg.settle_time / dt - 1e-9));
  const long window_steps = std::max(1L, static_cast<long>(std::lround(cfg.deadlock_window / dt)));
  bool& in_period = progress.settling.in_period;
  long& period_start = progress.settling.period_start;
  snapshot = p;

  record(0.0);
  if (all_at_goal(p) && controller.done(0.0)) {
    in_period = true;
    period_start = 0;
  }
  const Settling initial_settling = progress.settling;

  long& step = progress.step;
  // The order of the current step: with `advance` the commands and noise are set for it first.
  auto next_order = [&](bool advance) {
    const double t = step * dt;
    if (advance) {
      const WorldState world{t, p, v, sc.goals, scripted, drone};
      if (!independent || step == 0) controller.command(world, cmds);
      if (cfg.noise_std > 0.0)  // drawn in drone order, whatever the team
        for (int i = 0; i < n; ++i)
          if (!scripted[i]) noise[i] = cfg.noise_std * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    }
    return Order{t, step, advance, false, res.min_separation};
  };
  // Whether the swarm has settled at its goals after reaching step `at` in state q (updates the
  // settling period).
  auto settled = [&](const std::vector<Eigen::Vector3d>& q, Settling& st, long at) {
    if (controller.done(at * dt) && all_at_goal(q)) {
      if (!st.in_period) {
        st.in_period = true;
        st.period_start = at;
      }
    } else {
      st.in_period = false;
    }
    return st.in_period && cfg.stop_when_done && at - st.period_start >= settle_steps;
  };
  // Whether the run goes on after reaching `step` (the stopping rules, on the new state).
  auto goes_on = [&]() {
    const double t1 = step * dt;
    if (settled(p, progress.settling, step)) return false;
    if (controller.reactive() && step % window_steps == 0) {
      double moved = 0.0;
      for (int i = 0; i < n; ++i)
        if (!scripted[i]) moved = std::max(moved, (p[i] - snapshot[i]).norm());
      if (moved < cfg.deadlock_distance && !in_period && !all_at_goal(p)) {
        res.deadlock = true;
        res.deadlock_time = t1;
        return false;
      }
      snapshot = p;
    }
    return step < max_steps;
  };
  // A self-paced member takes the first order (the commands of step 0) and then gives itself the
  // orders the calling thread would give: the stopping rules on its replica (identical to the
  // calling thread's) decide alike, and the smallest separation it reads may be older (larger:
  // the pair cut stays safe, and does not change the result).
  auto pace_itself = [&](int m) {
    Replica& r = replicas[m];
    try {
      if (!await(published, 1)) return;
      Order o = order;
      if (o.stop) return;
      Settling st = initial_settling;
      long seen_builds = r.builds;
      for (long k = 0;; ++k) {
        if (!do_share(r, m, o, k)) return;
        if (!o.advance) return;
        catch_up(r, m, static_cast<int>(o.step & 1), o.step);
        if (first_diverged(static_cast<int>(o.step & 1)) >= 0) return;  // the calling thread reports it
        const long next = o.step + 1;
        const bool advance = !settled(r.p, st, next) && next < max_steps;
        double min_separation = o.min_separation;
        if (r.builds != seen_builds) {  // read when the lists are rebuilt: a line the calling thread writes
          seen_builds = r.builds;
          min_separation = booked_min_separation.value.load(std::memory_order_relaxed);
        }
        o = Order{next * dt, next, advance, false, min_separation};
      }
    } catch (...) {
      fail();
    }
  };
  // Member 0: the simulation loop; the controller, the recording and the stopping rules run here.
  // The next order is given (unless the members pace themselves) as soon as the stopping rules
  // have seen the new state; booking the last step's pairs (the pair lists alternate by parity),
  // the divergence check and the recording follow while the others work on it (the pair cut then
  // uses the smallest separation booked before: larger, still safe).
  auto run_simulation = [&]() {
    Replica& r0 = replicas[0];
    Order o = next_order(step < max_steps);
    long k = give(o);
    while (true) {
      if (!do_share(r0, 0, o, k)) return;  // the pair metrics of this state, the wind, the step
      if (!o.advance) {  // the pair metrics of the final state
        book_pairs(o.t, o.step);
        return;
      }
      catch_up(r0, 0, static_cast<int>(o.step & 1), o.step);  // the next state
      ++step;
      const Order next = next_order(goes_on());
      const long k_next = self_paced ? k + 1 : give(next);
      book_pairs(o.t, o.step);
      if (self_paced) booked_min_separation.value.store(res.min_separation, std::memory_order_relaxed);
      const double t1 = step * dt;
      const int diverged = first_diverged(static_cast<int>(o.step & 1));
      if (diverged >= 0)
        throw std::runtime_error("simulation diverged: drone " + std::to_string(diverged) + " at t = " + std::to_string(t1));
      if (step % record_every == 0) record(t1);
      o = next;
      k = k_next;
    }
  };
  auto job = [&](int m) {
    if (m > 0) return self_paced ? pace_itself(m) : follow_orders(m);
    try {
      run_simulation();
    } catch (...) {
      fail();
    }
    Order stop;
    stop.stop = true;
    give(stop);
  };
  team.run(job);
  if (error) std::rethrow_exception(error);
  if (use_grid) res.neighbor_builds = replicas[0].builds;
  for (const Replica& r : replicas)
    for (int i = 0; i < n; ++i) res.wind_time[i] += static_cast<double>(r.wind_steps[i]);
  for (int i = 0; i < n; ++i) res.wind_time[i] *= dt;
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
  return std::move(res);
}

}  // namespace windres::sim
