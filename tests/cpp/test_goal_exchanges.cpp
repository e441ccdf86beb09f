// Goal exchanges: the result is a permutation, no flight exceeds the bound, no candidate trade is
// left that would help, and a crossing pair is uncrossed.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "windres/geometry/drone_profile.hpp"
#include "windres/motion/straight_line_motion.hpp"
#include "windres/schedule/goal_exchanges.hpp"

using namespace windres;

namespace {

MotionLimits limits() { return MotionLimits{}; }

double duration(const PointRows& s, const PointRows& g, int i, int c) {
  return StraightLineMotion(s.row(i).transpose(), g.row(c).transpose(), limits()).duration();
}

double squared(const PointRows& s, const PointRows& g, int i, int c) { return (s.row(i) - g.row(c)).squaredNorm(); }

std::vector<int> every_goal(int n) {
  std::vector<int> c;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) c.push_back(k);
  return c;
}

}  // namespace

TEST(GoalExchanges, UncrossesTwoDronesOnALine) {
  PointRows s(2, 3), g(2, 3);
  s << 0, 0, 1, 1, 0, 1;
  g << 0, 2, 1, 1, 2, 1;
  const auto out = exchange_goals(s, g, {1, 0}, every_goal(2), 2, limits(), 100.0);
  EXPECT_EQ(out, (std::vector<int>{0, 1}));
}

TEST(GoalExchanges, MakesNoTradeWhoseNewFlightIsSlowerThanTheBound) {
  PointRows s(2, 3), g(2, 3);
  s << 0, 0, 1, 1, 0, 1;
  g << 0, 2, 1, 1, 2, 1;
  // Uncrossing would help, but the bound is below the uncrossed flights' time.
  const double uncrossed = duration(s, g, 0, 0);
  const auto out = exchange_goals(s, g, {1, 0}, every_goal(2), 2, limits(), uncrossed - 0.01);
  EXPECT_EQ(out, (std::vector<int>{1, 0}));
}

TEST(GoalExchanges, RandomFormationsEndAtAPairwiseOptimumWithinTheBound) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 5.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 12;
    PointRows s(n, 3), g(n, 3);
    for (int i = 0; i < n; ++i) s.row(i) << u(rng), u(rng), u(rng) * 0.6, g.row(i) << u(rng), u(rng), u(rng) * 0.6;
    std::vector<int> start(n);
    std::iota(start.begin(), start.end(), 0);
    std::shuffle(start.begin(), start.end(), rng);
    double bound = 0.0;
    for (int i = 0; i < n; ++i) bound = std::max(bound, duration(s, g, i, start[i]));
    const auto out = exchange_goals(s, g, start, every_goal(n), n, limits(), bound);
    std::vector<int> sorted = out;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < n; ++i) EXPECT_EQ(sorted[i], i);
    double before = 0.0, after = 0.0;
    for (int i = 0; i < n; ++i) {
      before += squared(s, g, i, start[i]), after += squared(s, g, i, out[i]);
      EXPECT_LE(duration(s, g, i, out[i]), bound);
    }
    EXPECT_LE(after, before);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        const double gain =
            squared(s, g, i, out[i]) + squared(s, g, j, out[j]) - squared(s, g, i, out[j]) - squared(s, g, j, out[i]);
        const bool allowed = duration(s, g, i, out[j]) <= bound && duration(s, g, j, out[i]) <= bound;
        EXPECT_FALSE(allowed && gain > 1e-6) << "trial " << trial << ": drones " << i << " and " << j;
      }
  }
}

TEST(GoalExchanges, RefusesAColumnListThatIsNotAPermutation) {
  PointRows s(2, 3), g(2, 3);
  s << 0, 0, 1, 1, 0, 1;
  g << 0, 2, 1, 1, 2, 1;
  EXPECT_THROW(exchange_goals(s, g, {0, 0}, every_goal(2), 2, limits(), 10.0), std::invalid_argument);
  EXPECT_THROW(exchange_goals(s, g, {0, 1}, {0, 1, 0}, 2, limits(), 10.0), std::invalid_argument);
}
