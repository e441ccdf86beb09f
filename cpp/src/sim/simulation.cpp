#include "windres/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace windres::sim {

namespace {
// Drones per part: 32, fewer where that gives a thread less than four parts (their cost varies
// across the formation: drones below others take more wind work); with one thread a part's own
// overhead is all that the size decides.
int part_size(int n, int threads) {
  if (threads == 1) return 32;
  return std::clamp((n + 4 * threads - 1) / (4 * threads), 1, 32);
}
}  // namespace

Simulation::Simulation(const Scenario& scenario, Controller& controller, const SimConfig& config)
    : sc_(scenario),
      controller_(controller),
      cfg_(config),
      model_(scenario.drone, config.downwash),
      s_(scenario, config, model_),
      independent_(controller.independent()),
      lists_(s_, model_, sc_.drone),
      wind_(s_, model_, sc_.drone),
      integrator_(s_, sc_, cfg_, model_),
      stopping_(sc_, cfg_, controller_, s_.scripted),
      rng_(config.seed) {
  const int n = s_.n;
  now_.p = sc_.starts;
  now_.v.assign(n, Eigen::Vector3d::Zero());
  for (int i = 0; i < n; ++i)
    if (s_.scripted[i]) {
      now_.p[i] = sc_.scripted[i].position(0.0);
      now_.v[i] = sc_.scripted[i].velocity(0.0);
    }
  if (s_.shape)
    for (const Eigen::Vector3d& u : now_.v) now_.speed.push_back(u.norm());
  next_ = now_;
  commands_.resize(n);
  for (int i = 0; i < n; ++i) commands_[i].position = now_.p[i];
  noise_.assign(cfg_.noise_std > 0.0 ? n : 0, Eigen::Vector3d::Zero());
  air_.assign(n, 0.0);
  estimates_.assign(n, Eigen::Vector3d::Zero());
  wind_steps_.assign(n, 0);
  record_every_ = cfg_.record_interval > 0.0 ? std::max(1L, std::lround(cfg_.record_interval / cfg_.dt)) : 1L;
  res_.n = n;
  res_.dt = cfg_.dt;
  res_.controller = controller_.name();
  res_.wind_time.assign(n, 0.0);
  const int threads = threads_for(cfg_.threads, n);
  team_ = std::make_unique<WorkerTeam>(threads);
  make_parts(team_->size());
}

void Simulation::make_parts(int threads) {
  const int n = s_.n, size = part_size(n, threads);
  const int count = (n + size - 1) / size;
  parts_.resize(count);
  const std::vector<int> rows = triangle_rows(n, std::max(1, count));
  for (int k = 0; k < count; ++k) {
    parts_[k].begin = k * size;
    parts_[k].end = std::min(n, (k + 1) * size);
    parts_[k].row_begin = rows[k];
    parts_[k].row_end = rows[k + 1];
  }
}

// The commands of the step from step `step`: whole-swarm controllers (and every controller's
// first, which checks the drone count) here, independent trackers by part in the step; then the
// noise, drawn in drone order.
void Simulation::give_commands(long step) {
  if (!independent_ || step == 0) {
    const WorldState world{step * cfg_.dt, now_.p, now_.v, sc_.goals, s_.scripted, sc_.drone};
    controller_.command(world, commands_);
  }
  if (cfg_.noise_std > 0.0)
    for (int i = 0; i < s_.n; ++i)
      if (!s_.scripted[i]) noise_[i] = cfg_.noise_std * Eigen::Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
}

// Whether this step rebuilds the candidate lists (grid mode); if so, their shared part is built.
bool Simulation::prepare_lists() {
  if (!s_.use_grid) return false;
  Drift drift;  // of the last step, since the last build
  for (const Part& part : parts_) drift.merge(part.outcome.drift);
  if (!lists_.decide_rebuild(now_, drift)) return false;
  lists_.build_shared(now_, static_cast<int>(parts_.size()));
  return true;
}

// The stepping strategy: every part of the step, dealt out to the team's threads.
void Simulation::take_step(long step, bool advance) {
  const bool rebuild = prepare_lists();
  const double cut = s_.use_grid ? lists_.pair_cut(res_.min_separation) : 0.0;
  team_->for_each_dealt(static_cast<int>(parts_.size()),
                        [&](int k) { step_part(parts_[k], k, step, advance, rebuild, cut); });
}

// One part of the step from step `step`: its lists (on a rebuild), its close pairs at the current
// state, and with `advance` its drones' commands, wind and next state.
void Simulation::step_part(Part& part, int k, long step, bool advance, bool rebuild, double cut) {
  if (rebuild) {
    lists_.build_pairs(now_, k, res_.min_separation, part.near);
    lists_.build_receivers(now_, part.begin, part.end, part.lists);
  }
  if (s_.use_grid) collect_listed_pairs(s_, now_.p, part.near, cut, part.close);
  else collect_pair_rows(s_, now_.p, part.row_begin, part.row_end, part.close);
  if (!advance) return;
  if (independent_ && step > 0) controller_.command_range(step * cfg_.dt, part.begin, part.end, commands_);
  wind_.at_receivers(now_, s_.use_grid ? &part.lists : nullptr, part.begin, part.end, air_, wind_steps_);
  part.outcome = integrator_.step(now_, next_, part.begin, part.end, commands_, Disturbances{air_, noise_}, estimates_,
                                  (step + 1) * cfg_.dt, s_.use_grid ? &lists_.reference() : nullptr);
}

void Simulation::book_pairs(long step) {
  for (const Part& part : parts_) pair_book_.book(part.close, step * cfg_.dt, step, res_);
  pair_book_.close_step(step);
}

// Ends the run if some drone's position stopped being finite in the step to `step`.
void Simulation::check_finite(long step) const {
  int first = -1;
  for (const Part& part : parts_) {
    const int i = part.outcome.diverged;
    if (i >= 0 && (first < 0 || i < first)) first = i;
  }
  if (first >= 0)
    throw std::runtime_error("simulation diverged: drone " + std::to_string(first) +
                             " at t = " + std::to_string(step * cfg_.dt));
}

void Simulation::reserve_recording() {
  if (!cfg_.record) return;
  const std::size_t n = static_cast<std::size_t>(s_.n);
  const std::size_t frames = static_cast<std::size_t>(std::ceil(cfg_.max_time / cfg_.dt) / record_every_) + 2;
  if (frames * n < (std::size_t(1) << 27)) {  // do not reserve absurd amounts for long time-outs
    res_.times.reserve(frames);
    res_.positions.reserve(frames * n * 3);
    res_.velocities.reserve(frames * n * 3);
  }
}

void Simulation::record(double t) {
  if (!cfg_.record) return;
  res_.times.push_back(t);
  if (s_.n == 0) return;
  // Eigen::Vector3d is three contiguous doubles: a frame is one block copy.
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "frames are copied as blocks of doubles");
  const std::size_t values = 3 * static_cast<std::size_t>(s_.n);
  res_.positions.insert(res_.positions.end(), now_.p[0].data(), now_.p[0].data() + values);
  res_.velocities.insert(res_.velocities.end(), now_.v[0].data(), now_.v[0].data() + values);
}

RunResult Simulation::run() {
  reserve_recording();
  const auto wall_start = std::chrono::steady_clock::now();
  record(0.0);
  stopping_.start(now_.p);
  long step = 0;
  bool advance = stopping_.goes_on(step, now_.p, res_);
  if (advance) give_commands(step);
  while (true) {
    take_step(step, advance);
    if (!advance) {  // the pair metrics of the final state
      book_pairs(step);
      break;
    }
    std::swap(now_, next_);
    ++step;
    advance = stopping_.goes_on(step, now_.p, res_);
    if (advance) give_commands(step);
    book_pairs(step - 1);
    check_finite(step);
    if (step % record_every_ == 0) record(step * cfg_.dt);
  }
  res_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  finish(step);
  return std::move(res_);
}

void Simulation::finish(long steps) {
  if (s_.use_grid) res_.neighbor_builds = lists_.builds();
  for (int i = 0; i < s_.n; ++i) res_.wind_time[i] = static_cast<double>(wind_steps_[i]) * cfg_.dt;
  PairBook::sort_collisions(res_);
  res_.steps = steps;
  res_.end_time = steps * cfg_.dt;
  if (cfg_.record && (res_.times.empty() || res_.times.back() < res_.end_time - 1e-12)) record(res_.end_time);
  stopping_.finish(res_);
}

}  // namespace windres::sim
