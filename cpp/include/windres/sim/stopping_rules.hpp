#pragma once
// When a run ends, in one place: once every controlled drone has been within tolerance of its
// goal, with the controller done, for the settle time (stop_when_done); when a reactive controller
// made no progress over a whole window (deadlock); at the time-out. And what the result says
// about it (reached and makespan, deadlock, timed out). What the rules need from a state is
// observed by ranges of drones and merged, so that the ranges can be observed at once; the
// verdict is a function of the merged observation and the settling period so far.
#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "windres/sim/run_result.hpp"
#include "windres/sim/simulator.hpp"
#include "windres/sim/world_state.hpp"

namespace windres::sim {

// What the stopping rules saw of drones [begin, end) at one step: whether the controller is done,
// whether the range's controlled drones are at their goals (looked at only where a rule needs it),
// and at the end of a deadlock window how far the farthest of them moved over the window.
struct GoalProgress {
  bool done = true;
  bool at_goal = true;
  double moved = 0.0;
  void merge(const GoalProgress& o) {
    done = done && o.done;
    at_goal = at_goal && o.at_goal;
    moved = std::max(moved, o.moved);
  }
};

// Whether every controlled drone has been at its goal (and the controller done) since period_start.
struct Settling {
  bool in_period = false;
  long period_start = 0;
};

struct Verdict {
  bool goes_on = false;  // the run takes the step from this step
  bool deadlock = false;
};

class StoppingRules {
 public:
  StoppingRules(const Scenario& scenario, const SimConfig& config, const Controller& controller,
                const std::vector<char>& scripted);

  // The state at step 0: the settling period may start there.
  Settling start(const std::vector<Eigen::Vector3d>& p);
  // What the rules need of drones [begin, end) at step `step` (p: the state there); at the end of
  // a deadlock window their positions start the next one. Ranges may be observed at once.
  GoalProgress observe(long step, const std::vector<Eigen::Vector3d>& p, int begin, int end);
  // Whether the run takes the step from step `step` (0: the first), given the merged observation
  // of the state there; updates the settling period.
  Verdict judge(long step, const GoalProgress& progress, Settling& settling) const;
  // After the last step: reached and makespan, or timed out.
  void finish(const Settling& settling, RunResult& res) const;

 private:
  bool at_goal(const std::vector<Eigen::Vector3d>& p, int begin, int end) const;
  bool window_ends(long step) const { return controller_.reactive() && step % window_steps_ == 0; }

  const Scenario& scenario_;
  const SimConfig& cfg_;
  const Controller& controller_;
  const std::vector<char>& scripted_;
  long max_steps_, settle_steps_, window_steps_;
  std::vector<Eigen::Vector3d> snapshot_;  // positions at the start of the deadlock window
};

}  // namespace windres::sim
