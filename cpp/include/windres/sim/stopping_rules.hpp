#pragma once
// When a run ends, in one place: once every controlled drone has been within tolerance of its
// goal, with the controller done, for the settle time (stop_when_done); when a reactive controller
// made no progress over a whole window (deadlock); at the time-out. And what the result says
// about it (reached and makespan, deadlock, timed out).
#include <Eigen/Core>
#include <vector>

#include "windres/sim/run_result.hpp"
#include "windres/sim/simulator.hpp"
#include "windres/sim/world_state.hpp"

namespace windres::sim {

class StoppingRules {
 public:
  StoppingRules(const Scenario& scenario, const SimConfig& config, const Controller& controller,
                const std::vector<char>& scripted);

  // The state at step 0 (the settling period may start there).
  void start(const std::vector<Eigen::Vector3d>& p);
  // Whether the run takes the step from step `step` (0: the first); p is the state there. Sets
  // the deadlock in res.
  bool goes_on(long step, const std::vector<Eigen::Vector3d>& p, RunResult& res);
  // After the last step: reached and makespan, or timed out.
  void finish(RunResult& res) const;

 private:
  bool all_at_goal(const std::vector<Eigen::Vector3d>& p) const;
  bool settled(long step, const std::vector<Eigen::Vector3d>& p);
  bool deadlocked(long step, const std::vector<Eigen::Vector3d>& p);

  const Scenario& scenario_;
  const SimConfig& cfg_;
  const Controller& controller_;
  const std::vector<char>& scripted_;
  long max_steps_, settle_steps_, window_steps_;
  // Whether every controlled drone has been at its goal (and the controller done) since period_start.
  bool in_period_ = false;
  long period_start_ = 0;
  std::vector<Eigen::Vector3d> snapshot_;  // positions at the start of the deadlock window
};

}  // namespace windres::sim
