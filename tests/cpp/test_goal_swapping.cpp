// Algorithm 2: goal swapping keeps plans valid and never lengthens them.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "test_support.hpp"
#include "windres/grid/continuous_validation.hpp"
#include "windres/schedule/goal_swapping.hpp"

using namespace windres;

TEST(GoalSwapping, RuleAcceptsAnObviouslyBetterSwap) {
  // Drone 0 at x=0 is sent to x=4 and drone 1 at x=4.5 to x=0.5: crossing far; swapped, both hop 0.5 m.
  const DroneProfile profile = fixtures::test_profile();
  Formation::Points s(2, 3), g(2, 3);
  s << 0, 0, 1, 4.5, 0.5, 1;
  g << 4, 0.5, 1, 0.5, 0, 1;
  const Formation f(profile, s, g, GridSpec(0.1, 0.1), 1);
  const double after =
      goal_swap_gain(f, 0, 1, 0.0, 0.0, g.row(0).transpose(), g.row(1).transpose(), Compatibility::Partial, 0.02);
  ASSERT_GT(after, 0.0);
  EXPECT_LT(after, 2.0);
  // The swapped pair is already optimal: swapping back is refused.
  Formation h(profile, s, g, GridSpec(0.1, 0.1), 1);
  h.set_goal(0, g.row(1).transpose());
  h.set_goal(1, g.row(0).transpose());
  EXPECT_LT(goal_swap_gain(h, 0, 1, 0.0, 0.0, g.row(1).transpose(), g.row(0).transpose(), Compatibility::Partial, 0.02),
            0.0);
}

TEST(GoalSwapping, NeverWorseAndAlwaysValid) {
  const DroneProfile profile = fixtures::test_profile();
  std::mt19937_64 rng(31);
  int improved = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const int n = 16;
    Formation::Points s(n, 3), g(n, 3);
    for (int i = 0; i < n; ++i) {
      s.row(i) = Eigen::Vector3d(0.5 * (i % 4), 0.5 * (i / 4), 0.5).transpose();
      g.row(i) = Eigen::Vector3d(3.0 + 0.5 * ((i * 7) % 4), 0.5 * (((i * 7) / 4) % 4), 1.5 + 0.3 * (i % 2)).transpose();
    }
    // A scrambled assignment (drone i to goal row perm[i]) leaves room for swaps.
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    Formation::Points assigned(n, 3);
    for (int i = 0; i < n; ++i) assigned.row(i) = g.row(perm[i]);
    Formation f(profile, s, assigned, GridSpec(0.1, 0.1), 1);
    GoalSwapOptions opt;
    opt.seed = trial;
    opt.k_max = 15;
    opt.schedule = ScheduleOptions{60, 2, static_cast<std::uint64_t>(trial), true, 0.02};
    GoalSwapResult r;
    try {
      r = optimize_by_goal_swapping(f, g, perm, Compatibility::Partial, opt);
    } catch (const std::runtime_error&) {
      continue;
    }
    EXPECT_LE(r.schedule.makespan, r.initial_makespan + 1e-9);
    improved += r.schedule.makespan < r.initial_makespan - 1e-9;
    // The formation now flies the returned assignment; its schedule holds in continuous time.
    for (int i = 0; i < n; ++i) EXPECT_LT((f.motions()[i].goal() - g.row(r.assignment[i]).transpose()).norm(), 1e-12);
    std::vector<int> sorted = r.assignment;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < n; ++i) EXPECT_EQ(sorted[i], i);
    std::vector<PolynomialTrajectory> trajectories;
    std::vector<double> t;
    for (int i = 0; i < n; ++i) {
      trajectories.push_back(f.motions()[i].to_polynomial());
      t.push_back(r.schedule.start_steps[i] * 0.1);
    }
    EXPECT_TRUE(validate_continuous(profile, trajectories, t, 0.002, Compatibility::Partial, false).valid);
  }
  EXPECT_GT(improved, 0);
}
