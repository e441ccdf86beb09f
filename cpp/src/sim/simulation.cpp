#include "windres/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace windres::sim {

namespace {
// Drones per part: 32, fewer where that gives a thread less than eight parts (the blocks of the
// threads are cut between parts: their work varies across the formation, drones below others take
// more wind work); with one thread a part's own overhead is all that the size decides.
int part_size(int n, int threads) {
  if (threads == 1) return 32;
  return std::clamp((n + 8 * threads - 1) / (8 * threads), 1, 32);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
  const long frames = static_cast<long>(std::ceil(cfg_.max_time / cfg_.dt) / record_every_) + 2;
  // Every frame of the longest run, unless that is absurd (a long time-out): then about 6 MB each for the positions
  // and velocities, doubled as the run goes on.
  frames_first_ = frames * std::max(1, n) < (1L << 27) ? frames : std::max(16L, (1L << 18) / std::max(1, n));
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
  deal_parts();
}

// Cuts the parts into one block of consecutive parts per member, of about equal time: a part is
// expected to take its drones times the seconds per drone of the block it was in since the last
// deal (by drone counts before the first), and the calling thread's books are added to its block.
// Which member steps a part does not change the result.
void Simulation::deal_parts() {
  const int members = team_->size(), count = static_cast<int>(parts_.size());
  members_.resize(members);
  if (blocks_.size() != static_cast<std::size_t>(members + 1)) {
    blocks_.assign(members + 1, count);  // all to member 0 until dealt
    blocks_[0] = 0;
  }
  std::vector<double> per_drone(members, 1.0);
  bool timed = true;  // every block that holds drones was timed
  for (int m = 0; m < members; ++m) {
    const int drones = blocks_[m] < blocks_[m + 1] ? parts_[blocks_[m + 1] - 1].end - parts_[blocks_[m]].begin : 0;
    if (drones > 0) per_drone[m] = members_[m].parts / drones;
    timed = timed && (drones == 0 || members_[m].parts > 0.0);
  }
  if (!timed) per_drone.assign(members, 1.0);
  std::vector<double> time(count + 1, timed ? members_[0].books : 0.0);  // time[k]: of the books and parts [0, k)
  for (int m = 0, k = 0; m < members; ++m)
    for (; k < blocks_[m + 1]; ++k) time[k + 1] = time[k] + per_drone[m] * (parts_[k].end - parts_[k].begin);
  for (int m = 1; m < members; ++m) {
    const double target = time[count] * m / members;
    int k = blocks_[m - 1];
    while (k < count && time[k + 1] <= target) ++k;
    if (k < count && target - time[k] > time[k + 1] - target) ++k;  // the nearer cut
    blocks_[m] = k;
  }
  blocks_[members] = count;
  for (Member& m : members_) m.parts = m.books = 0.0;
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
  GoalProgress progress;
  RangeOutcome outcome;
  for (const Member& member : members_) {
    outcome.merge(member.steps[parity].outcome);
    progress.merge(member.steps[parity].progress);
  }
  const Drift& drift = outcome.drift;
  plan.diverged = outcome.diverged;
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
  if (cfg_.record && plan.step > 0 && plan.step % record_every_ == 0) plan.frame = plan.step / record_every_;
  // The buffers double when the frame reaches their size (a function of the frame alone).
  const long ratio = plan.frame / frames_first_;
  plan.grow_frames = plan.frame >= frames_first_ && plan.frame % frames_first_ == 0 && (ratio & (ratio - 1)) == 0;
  const bool commands = plan.advance && (!independent_ || plan.step == 0);
  plan.calling_thread_first = commands || plan.rebuild || plan.diverged >= 0 || plan.grow_frames;
}

// The stepping strategy, run by every member of the team: its share of the parts of each step,
// then the meeting; the calling thread (member 0) also keeps the books meanwhile, and does what
// must precede a step before a second meeting where a plan says so.
void Simulation::member_steps(int member, Plan plan) {
  while (true) {
    if (plan.calling_thread_first) {
      if (member == 0) prepare(plan);  // throws if the last step diverged
      if (plan.diverged >= 0 || !team_->meet(member)) return;
    }
    step_block(member, plan);
    if (!team_->meet(member) || !plan.advance) break;
    plan = next_plan(plan);
  }
  if (member == 0) last_ = plan;
}

// The member's block of parts (and the calling thread's books), timed for the next deal.
void Simulation::step_block(int member, const Plan& plan) {
  BlockStep& found = members_[member].steps[plan.step & 1];
  found.close.clear();
  found.outcome = RangeOutcome{};
  found.progress = GoalProgress{};
  if (team_->size() == 1) {
    for (int k = 0; k < static_cast<int>(parts_.size()); ++k) step_part(k, plan, found);
    keep_books(plan);
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  for (int k = blocks_[member]; k < blocks_[member + 1]; ++k) step_part(k, plan, found);
  const auto parts_done = std::chrono::steady_clock::now();
  members_[member].parts += std::chrono::duration<double>(parts_done - start).count();
  if (member == 0) {
    keep_books(plan);
    members_[0].books += seconds_since(parts_done);
  }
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
  if (plan.rebuild) {
    deal_parts();  // by the work of the lists built last
    lists_.build_shared(now, static_cast<int>(parts_.size()));
  }
  if (plan.grow_frames) size_frames(2 * plan.frame);
}

// One part of the step: its lists (on a rebuild), its close pairs at the current state, and if
// the step is taken its drones' commands, wind, next state and what the stopping rules need there.
void Simulation::step_part(int k, const Plan& plan, BlockStep& found) {
  Part& part = parts_[k];
  const long step = plan.step;
  const SwarmState& now = state(step);
  if (plan.rebuild) {
    lists_.build_pairs(now, k, plan.min_separation, part.near);
    lists_.build_receivers(now, part.begin, part.end, part.lists);
  }
  if (s_.use_grid) collect_listed_pairs(s_, now.p, part.near, plan.cut, found.close);
  else collect_pair_rows(s_, now.p, part.row_begin, part.row_end, found.close);
  if (plan.frame >= 0) record_range(plan.frame, now, part.begin, part.end);
  if (!plan.advance) return;
  SwarmState& next = states_[(step + 1) & 1];
  if (independent_ && step > 0) controller_.command_range(step * cfg_.dt, part.begin, part.end, commands_);
  wind_.at_receivers(now, s_.use_grid ? &part.lists : nullptr, part.begin, part.end, air_, wind_steps_);
  found.outcome.merge(integrator_.step(now, next, part.begin, part.end, commands_, Disturbances{air_, noise_[step & 1]},
                                       estimates_, (step + 1) * cfg_.dt, s_.use_grid ? &lists_.reference() : nullptr));
  found.progress.merge(stopping_.observe(step + 1, next.p, part.begin, part.end));
}

// The calling thread's books while the others step: the last step's pair metrics, the time of
// this step's frame, the noise of the next step (drawn in drone order; the last draw may go unused).
void Simulation::keep_books(const Plan& plan) {
  const long step = plan.step;
  if (step > 0) book_pairs(step - 1);
  booked_[step & 1].min_separation = res_.min_separation;
  if (plan.frame >= 0) res_.times.push_back(step * cfg_.dt);
  if (plan.advance) draw_noise(noise_[(step + 1) & 1]);
}

void Simulation::draw_noise(std::vector<Eigen::Vector3d>& noise) {
  if (cfg_.noise_std > 0.0)
    for (int i = 0; i < s_.n; ++i)
      if (!s_.scripted[i]) noise[i] = cfg_.noise_std * Eigen::Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
}

void Simulation::book_pairs(long step) {
  for (const Member& member : members_) pair_book_.book(member.steps[step & 1].close, step * cfg_.dt, step, res_);
  pair_book_.close_step(step);
}

// The frame buffers hold `frames` frames (a resize leaves new frames unwritten: HugePageAllocator);
// only while no part records.
void Simulation::size_frames(long frames) {
  if (!cfg_.record) return;
  const std::size_t values = static_cast<std::size_t>(frames) * 3 * static_cast<std::size_t>(s_.n);
  res_.positions.resize(values);
  res_.velocities.resize(values);
}

void Simulation::record_range(long frame, const SwarmState& state, int begin, int end) {
  if (begin >= end) return;
  // Eigen::Vector3d is three contiguous doubles: a range of a frame is one block copy.
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "frames are copied as blocks of doubles");
  const std::size_t at = (static_cast<std::size_t>(frame) * s_.n + begin) * 3;
  const std::size_t values = 3 * static_cast<std::size_t>(end - begin);
  std::copy(state.p[begin].data(), state.p[begin].data() + values, res_.positions.begin() + at);
  std::copy(state.v[begin].data(), state.v[begin].data() + values, res_.velocities.begin() + at);
}

// The final state's frame where the last step did not record it; the buffers keep the frames taken.
void Simulation::record_final(const Plan& last) {
  if (!cfg_.record) return;
  if (res_.times.empty() || res_.times.back() < res_.end_time - 1e-12) {
    const long frame = static_cast<long>(res_.times.size());
    if (static_cast<std::size_t>(3 * (frame + 1) * s_.n) > res_.positions.size()) size_frames(frame + 1);
    res_.times.push_back(res_.end_time);
    record_range(frame, state(last.step), 0, s_.n);
  }
  size_frames(static_cast<long>(res_.times.size()));
}

RunResult Simulation::run() {
  size_frames(frames_first_);
  const auto wall_start = std::chrono::steady_clock::now();
  if (cfg_.record) {
    res_.times.push_back(0.0);
    record_range(0, state(0), 0, s_.n);
  }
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
  record_final(last);
  stopping_.finish(last.settling, res_);
}

}  // namespace windres::sim
