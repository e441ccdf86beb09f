#include "windres/sim/stopping_rules.hpp"

#include <cmath>

namespace windres::sim {

StoppingRules::StoppingRules(const Scenario& scenario, const SimConfig& config, const Controller& controller,
                             const std::vector<char>& scripted)
    : scenario_(scenario), cfg_(config), controller_(controller), scripted_(scripted) {
  max_steps_ = static_cast<long>(std::ceil(cfg_.max_time / cfg_.dt - 1e-9));
  settle_steps_ = static_cast<long>(std::ceil(cfg_.settle_time / cfg_.dt - 1e-9));
  window_steps_ = std::max(1L, static_cast<long>(std::lround(cfg_.deadlock_window / cfg_.dt)));
}

bool StoppingRules::at_goal(const std::vector<Eigen::Vector3d>& p, int begin, int end) const {
  const double tol2 = cfg_.goal_tolerance * cfg_.goal_tolerance;
  for (int i = begin; i < end; ++i)
    if (!scripted_[i] && (p[i] - scenario_.goals[i]).squaredNorm() > tol2) return false;
  return true;
}

Settling StoppingRules::start(const std::vector<Eigen::Vector3d>& p) {
  snapshot_ = p;
  Settling settling;
  if (at_goal(p, 0, static_cast<int>(p.size())) && controller_.done(0.0)) settling.in_period = true;
  return settling;
}

GoalProgress StoppingRules::observe(long step, const std::vector<Eigen::Vector3d>& p, int begin, int end) {
  GoalProgress out;
  const bool window_end = window_ends(step);
  out.done = controller_.done(step * cfg_.dt);
  if (out.done || window_end) out.at_goal = at_goal(p, begin, end);
  if (window_end)
    for (int i = begin; i < end; ++i)
      if (!scripted_[i]) {
        out.moved = std::max(out.moved, (p[i] - snapshot_[i]).norm());
        snapshot_[i] = p[i];  // unused if the run stops here
      }
  return out;
}

Verdict StoppingRules::judge(long step, const GoalProgress& progress, Settling& settling) const {
  if (step == 0) return {step < max_steps_, false};  // the first step: start() has seen the state
  if (progress.done && progress.at_goal) {
    if (!settling.in_period) {
      settling.in_period = true;
      settling.period_start = step;
    }
  } else {
    settling.in_period = false;
  }
  if (settling.in_period && cfg_.stop_when_done && step - settling.period_start >= settle_steps_) return {false, false};
  // A reactive controller made no progress over the window that ends here.
  if (window_ends(step) && progress.moved < cfg_.deadlock_distance && !settling.in_period && !progress.at_goal)
    return {false, true};
  return {step < max_steps_, false};
}

void StoppingRules::finish(const Settling& settling, RunResult& res) const {
  if (settling.in_period) {
    res.reached = true;
    res.makespan = settling.period_start * cfg_.dt;
  } else if (!res.deadlock) {
    res.timed_out = true;
  }
}

}  // namespace windres::sim
