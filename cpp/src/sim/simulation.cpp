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
  SwarmState& start = states_[0];
  start.p = sc_.starts;
  start.v.assign(n, Eigen::Vector3d::Zero());
  for (int i = 0; i < n; ++i)
    if (s_.scripted[i]) {
      start.p[i] = sc_.scripted[i].position(0.0);
      start.v[i] = sc_.scripted[i].velocity(0.0);
    }
  if (s_.shape)
    for (const Eigen::Vector3d& u : start.v) start.speed.push_back(u.norm());
  states_[1] = start;
  commands_.resize(n);
  for (int i = 0; i < n; ++i) commands_[i].position = start.p[i];
  for (auto& noise : noise_) noise.assign(cfg_.noise_std > 0.0 ? n : 0, Eigen::Vector3d::Zero());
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
  const int count = std::max(1, (n + size - 1) / size);  // a swarm of none has one (empty) part
  parts_.resize(count);
  const std::vector<int> rows = triangle_rows(n, std::max(1, count));
  for (int k = 0; k < count; ++k) {
    parts_[k].begin = k * size;
    parts_[k].end = std::min(n, (k + 1) * size);
    parts_[k].row_begin = rows[k];
    parts_[k].row_end = rows[k + 1];
  }
}

Simulation::Plan Simulation::first_plan() {
  Plan plan;
  plan.settling = stopping_.start(state(0).p);
  plan.advance = stopping_.judge(0, GoalProgress{}, plan.settling).goes_on;
  plan.rebuild = s_.use_grid;
  plan.min_separation = res_.min_separation;
  finish_plan(plan, nullptr);
  return plan;
}

// The plan of the step after `last`, from what its parts found (every member alike: the parts'
// findings of a step are read only after the meeting that ends it).
Simulation::Plan Simulation::next_plan(const Plan& last) const {
  Plan plan;
  plan.step = last.step + 1;
  const int parity = static_cast<int>(last.step & 1);
  Drift drift;  // of the last step, since the last build
  GoalProgress progress;
  for (const Part& part : parts_) {
    const PartStep& found = part.steps[parity];
    drift.merge(found.outcome.drift);
    progress.merge(found.progress);
    const int i = found.outcome.diverged;
    if (i >= 0 && (plan.diverged < 0 || i < plan.diverged)) plan.diverged = i;
  }
  plan.settling = last.settling;
  const Verdict verdict = stopping_.judge(plan.step, progress, plan.settling);
  plan.advance = verdict.goes_on;
  plan.deadlock = verdict.deadlock;
  plan.rebuild = s_.use_grid && lists_.needs_rebuild(drift);
  plan.min_separation = booked_[parity].min_separation;
  finish_plan(plan, plan.rebuild ? nullptr : &drift);
  return plan;
}

// The pair cut (`drift` since the last build; null: the step rebuilds), and whether the calling
// thread has work before the step.
void Simulation::finish_plan(Plan& plan, const Drift* drift) const {
  if (s_.use_grid) plan.cut = lists_.pair_cut(plan.min_separation, drift);
  const bool commands = plan.advance && (!independent_ || plan.step == 0);
  plan.calling_thread_first = commands || plan.rebuild || plan.diverged >= 0;
}

// The stepping strategy, run by every member of the team: its share of the parts of each step,
// then the meeting; the calling thread (member 0) also keeps the books meanwhile, and does what
// must precede a step before a second meeting where a plan says so.
void Simulation::member_steps(int member, Plan plan) {
  const int count = static_cast<int>(parts_.size()), stride = team_->size();
  while (true) {
    if (plan.calling_thread_first) {
      if (member == 0) prepare(plan);  // throws if the last step diverged
      if (plan.diverged >= 0 || !team_->meet(member)) return;
    }
    for (int k = member; k < count; k += stride) step_part(parts_[k], k, plan);
    if (member == 0) keep_books(plan);
    if (!team_->meet(member) || !plan.advance) break;
    plan = next_plan(plan);
  }
  if (member == 0) last_ = plan;
}

// What the calling thread does before a step: a whole-swarm controller's commands (and every
// controller's first, which checks the drone count), the divergence check of the last step, the
// shared part of a list rebuild.
void Simulation::prepare(const Plan& plan) {
  const SwarmState& now = state(plan.step);
  if (plan.advance && (!independent_ || plan.step == 0)) {
    const WorldState world{plan.step * cfg_.dt, now.p, now.v, sc_.goals, s_.scripted, sc_.drone};
    controller_.command(world, commands_);
  }
  if (plan.diverged >= 0)
    throw std::runtime_error("simulation diverged: drone " + std::to_string(plan.diverged) +
                             " at t = " + std::to_string(plan.step * cfg_.dt));
  if (plan.rebuild) lists_.build_shared(now, static_cast<int>(parts_.size()));
}

// One part of the step: its lists (on a rebuild), its close pairs at the current state, and if
// the step is taken its drones' commands, wind, next state and what the stopping rules need there.
void Simulation::step_part(Part& part, int k, const Plan& plan) {
  const long step = plan.step;
  const SwarmState& now = state(step);
  PartStep& found = part.steps[step & 1];
  if (plan.rebuild) {
    lists_.build_pairs(now, k, plan.min_separation, part.near);
    lists_.build_receivers(now, part.begin, part.end, part.lists);
  }
  if (s_.use_grid) collect_listed_pairs(s_, now.p, part.near, plan.cut, found.close);
  else collect_pair_rows(s_, now.p, part.row_begin, part.row_end, found.close);
  if (!plan.advance) return;
  SwarmState& next = states_[(step + 1) & 1];
  if (independent_ && step > 0) controller_.command_range(step * cfg_.dt, part.begin, part.end, commands_);
  wind_.at_receivers(now, s_.use_grid ? &part.lists : nullptr, part.begin, part.end, air_, wind_steps_);
  found.outcome = integrator_.step(now, next, part.begin, part.end, commands_, Disturbances{air_, noise_[step & 1]},
                                   estimates_, (step + 1) * cfg_.dt, s_.use_grid ? &lists_.reference() : nullptr);
  found.progress = stopping_.observe(step + 1, next.p, part.begin, part.end);
}

// The calling thread's books while the others step: the last step's pair metrics, the frame of
// this step's state, the noise of the next step (drawn in drone order; the last draw may go unused).
void Simulation::keep_books(const Plan& plan) {
  const long step = plan.step;
  if (step > 0) book_pairs(step - 1);
  booked_[step & 1].min_separation = res_.min_separation;
  if (step > 0 && step % record_every_ == 0) record(step * cfg_.dt, state(step));
  if (plan.advance) draw_noise(noise_[(step + 1) & 1]);
}

void Simulation::draw_noise(std::vector<Eigen::Vector3d>& noise) {
  if (cfg_.noise_std > 0.0)
    for (int i = 0; i < s_.n; ++i)
      if (!s_.scripted[i]) noise[i] = cfg_.noise_std * Eigen::Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
}

void Simulation::book_pairs(long step) {
  for (const Part& part : parts_) pair_book_.book(part.steps[step & 1].close, step * cfg_.dt, step, res_);
  pair_book_.close_step(step);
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

void Simulation::record(double t, const SwarmState& state) {
  if (!cfg_.record) return;
  res_.times.push_back(t);
  if (s_.n == 0) return;
  // Eigen::Vector3d is three contiguous doubles: a frame is one block copy.
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "frames are copied as blocks of doubles");
  const std::size_t values = 3 * static_cast<std::size_t>(s_.n);
  res_.positions.insert(res_.positions.end(), state.p[0].data(), state.p[0].data() + values);
  res_.velocities.insert(res_.velocities.end(), state.v[0].data(), state.v[0].data() + values);
}

RunResult Simulation::run() {
  reserve_recording();
  const auto wall_start = std::chrono::steady_clock::now();
  record(0.0, state(0));
  const Plan first = first_plan();
  draw_noise(noise_[0]);
  auto steps = [&](int member) { member_steps(member, first); };
  team_->run(steps);
  book_pairs(last_.step);  // the pair metrics of the final state
  res_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  finish(last_);
  return std::move(res_);
}

void Simulation::finish(const Plan& last) {
  const long steps = last.step;
  if (last.deadlock) {
    res_.deadlock = true;
    res_.deadlock_time = steps * cfg_.dt;
  }
  if (s_.use_grid) res_.neighbor_builds = lists_.builds();
  for (int i = 0; i < s_.n; ++i) res_.wind_time[i] = static_cast<double>(wind_steps_[i]) * cfg_.dt;
  PairBook::sort_collisions(res_);
  res_.steps = steps;
  res_.end_time = steps * cfg_.dt;
  if (cfg_.record && (res_.times.empty() || res_.times.back() < res_.end_time - 1e-12))
    record(res_.end_time, state(steps));
  stopping_.finish(last.settling, res_);
}

}  // namespace windres::sim
