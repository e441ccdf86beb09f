#include "windres/schedule/goal_swapping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

namespace windres {

double goal_swap_gain(const Formation& f, int a, int b, double t_a, double t_b, const Eigen::Vector3d& goal_a,
                      const Eigen::Vector3d& goal_b, const PairModes& modes, double exact_interval) {
  // The pair keeps its goal rows between them, so its own mode does not change with the swap.
  const Compatibility mode = modes.of(a, b);
  const DroneProfile& profile = f.profile();
  const GridSpec& grid = f.grid();
  const double before = std::max(t_a + f.motions()[a].duration(), t_b + f.motions()[b].duration());
  // Swapped: a flies to b's goal and b to a's.
  std::vector<StraightLineMotion> swapped{StraightLineMotion(f.motions()[a].start(), goal_b, profile.limits()),
                                          StraightLineMotion(f.motions()[b].start(), goal_a, profile.limits())};
  const std::vector<Footprint> fps{compute_footprint(profile, swapped[0], grid, true),
                                   compute_footprint(profile, swapped[1], grid, true)};
  DelayMatrix d = pairwise_delays(fps, mode);
  if (exact_interval > 0.0) {
    const std::vector<FlightShape> flights{FlightShape{&swapped[0]}, FlightShape{&swapped[1]}};
    d = refine_delays(d, flights, profile, grid.step(), mode, exact_interval, 1);
  }
  const double t0 = grid.step() * std::floor(std::min(t_a, t_b) / grid.step() + 1e-9);
  double after = std::numeric_limits<double>::infinity();
  for (auto [first, second] : {std::pair{0, 1}, std::pair{1, 0}}) {
    if (!d.exists(first, second)) continue;
    const double t_second = t0 + d.at(first, second) * grid.step();
    after = std::min(after, std::max(t0 + swapped[first].duration(), t_second + swapped[second].duration()));
  }
  return after < before - 1e-9 ? after : -1.0;
}

namespace {

// Algorithm 1 on the current goals; an infeasible plan counts as an infinite makespan.
Schedule schedule_or_infinite(const Formation& f, const PairModes& mode, const ScheduleOptions& opt) {
  try {
    return f.schedule(mode, opt);
  } catch (const std::runtime_error&) {
    Schedule s;
    s.makespan = std::numeric_limits<double>::infinity();
    return s;
  }
}

int last_to_finish(const Formation& f, const Schedule& s) {
  int c = 0;
  double best = -1.0;
  for (int i = 0; i < f.size(); ++i) {
    const double finish = s.start_steps[i] * f.grid().step() + f.motions()[i].duration();
    if (finish > best) {
      best = finish;
      c = i;
    }
  }
  return c;
}

}  // namespace

GoalSwapResult optimize_by_goal_swapping(Formation& f, const Formation::Points& goals, std::vector<int> assignment,
                                         const PoseBoundPairs& bound, const GoalSwapOptions& opt) {
  const int n = f.size();
  if (static_cast<int>(assignment.size()) != n)
    throw std::invalid_argument("goal swapping: one goal row per drone needed");
  for (int g : assignment)
    if (g < 0 || g >= goals.rows())
      throw std::invalid_argument("goal swapping: goal row " + std::to_string(g) + " does not exist");
  if (opt.k_max < 1 || opt.candidates < 1)
    throw std::invalid_argument("goal swapping: k_max and candidates must be >= 1");
  auto goal = [&](int drone) { return Eigen::Vector3d(goals.row(assignment[drone]).transpose()); };

  GoalSwapResult result;
  PairModes mode = bound.modes_for(assignment);
  Schedule current = schedule_or_infinite(f, mode, opt.schedule);
  result.initial_makespan = current.makespan;
  result.schedule = current;
  result.assignment = assignment;
  if (n < 2 || !std::isfinite(current.makespan)) {
    if (!std::isfinite(current.makespan)) f.schedule(mode, opt.schedule);  // rethrow with the blocking drones
    return result;
  }

  std::mt19937_64 rng(opt.seed);
  std::vector<int> others(n);
  std::iota(others.begin(), others.end(), 0);
  for (int k = 1; k <= opt.k_max; ++k) {
    // Find a pair satisfying the rule; the drone that finishes last is the one worth swapping
    // (min-conflict again), paired with candidates in random order.
    const int c = last_to_finish(f, current);
    std::shuffle(others.begin(), others.end(), rng);
    int partner = -1;
    const double step = f.grid().step();
    for (int t = 0, tested = 0; t < n && tested < opt.candidates; ++t) {
      const int j = others[t];
      if (j == c) continue;
      ++tested;
      if (goal_swap_gain(f, c, j, current.start_steps[c] * step, current.start_steps[j] * step, goal(c), goal(j), mode,
                         opt.schedule.exact_interval) >= 0.0) {
        partner = j;
        break;
      }
    }
    if (partner < 0) break;  // no pair satisfies the rule: a local minimum
    std::swap(assignment[c], assignment[partner]);
    f.set_goal(c, goal(c));
    f.set_goal(partner, goal(partner));
    ++result.swaps_tried;
    const PairModes swapped_mode = bound.modes_for(assignment);
    const Schedule s = schedule_or_infinite(f, swapped_mode, opt.schedule);
    if (s.makespan < current.makespan - 1e-9) {
      current = s;
      result.schedule = s;
      result.assignment = assignment;
      mode = swapped_mode;
      ++result.swaps_kept;
      k = 0;
    } else {  // Algorithm 2, line 8: undo the swap
      std::swap(assignment[c], assignment[partner]);
      f.set_goal(c, goal(c));
      f.set_goal(partner, goal(partner));
    }
  }
  return result;
}

}  // namespace windres
