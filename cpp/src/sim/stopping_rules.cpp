#include "windres/sim/stopping_rules.hpp"

#include <algorithm>
#include <cmath>

namespace windres::sim {

StoppingRules::StoppingRules(const Scenario& scenario, const SimConfig& config, const Controller& controller,
                             const std::vector<char>& scripted)
    : scenario_(scenario), cfg_(config), controller_(controller), scripted_(scripted) {
  max_steps_ = static_cast<long>(std::ceil(cfg_.max_time / cfg_.dt - 1e-9));
  settle_steps_ = static_cast<long>(std::ceil(cfg_.settle_time / cfg_.dt - 1e-9));
  window_steps_ = std::max(1L, static_cast<long>(std::lround(cfg_.deadlock_window / cfg_.dt)));
}

bool StoppingRules::all_at_goal(const std::vector<Eigen::Vector3d>& p) const {
  const double tol2 = cfg_.goal_tolerance * cfg_.goal_tolerance;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!scripted_[i] && (p[i] - scenario_.goals[i]).squaredNorm() > tol2) return false;
  return true;
}

void StoppingRules::start(const std::vector<Eigen::Vector3d>& p) {
  snapshot_ = p;
  if (all_at_goal(p) && controller_.done(0.0)) {
    in_period_ = true;
    period_start_ = 0;
  }
}

// Whether the swarm has settled at its goals at step `step` (updates the settling period).
bool StoppingRules::settled(long step, const std::vector<Eigen::Vector3d>& p) {
  if (controller_.done(step * cfg_.dt) && all_at_goal(p)) {
    if (!in_period_) {
      in_period_ = true;
      period_start_ = step;
    }
  } else {
    in_period_ = false;
  }
  return in_period_ && cfg_.stop_when_done && step - period_start_ >= settle_steps_;
}

// Whether a reactive controller made no progress over the window that ends at step `step`.
bool StoppingRules::deadlocked(long step, const std::vector<Eigen::Vector3d>& p) {
  if (!controller_.reactive() || step % window_steps_ != 0) return false;
  double moved = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!scripted_[i]) moved = std::max(moved, (p[i] - snapshot_[i]).norm());
  if (moved < cfg_.deadlock_distance && !in_period_ && !all_at_goal(p)) return true;
  snapshot_ = p;
  return false;
}

bool StoppingRules::goes_on(long step, const std::vector<Eigen::Vector3d>& p, RunResult& res) {
  if (step == 0) return step < max_steps_;  // the first step: start() has seen the state
  if (settled(step, p)) return false;
  if (deadlocked(step, p)) {
    res.deadlock = true;
    res.deadlock_time = step * cfg_.dt;
    return false;
  }
  return step < max_steps_;
}

void StoppingRules::finish(RunResult& res) const {
  if (in_period_) {
    res.reached = true;
    res.makespan = period_start_ * cfg_.dt;
  } else if (!res.deadlock) {
    res.timed_out = true;
  }
}

}  // namespace windres::sim
