// Scheduling: pairwise delays against the paper's brute force, Theorem 1, infeasible orderings.
#include <gtest/gtest.h>

#include <numeric>

#include "test_support.hpp"
#include "windres/grid/continuous_validation.hpp"
#include "windres/grid/formation_footprints.hpp"
#include "windres/grid/plan_validation.hpp"
#include "windres/schedule/formation.hpp"

using namespace windres;

namespace {

// Pairs of flights that interact often: short flights in a small box, some stacked vertically.
std::pair<StraightLineMotion, StraightLineMotion> random_pair(std::mt19937_64& rng, const MotionLimits& lim) {
  auto p = [&] { return fixtures::random_point(rng, 1.5, 1.5, 0.5, 2.0); };
  return {StraightLineMotion(p(), p(), lim), StraightLineMotion(p(), p(), lim)};
}

}  // namespace

TEST(PairwiseDelays, EqualBruteForceOnRandomPairs) {
  const DroneProfile profile = fixtures::test_profile();
  const GridSpec grid(0.1, 0.1);
  std::mt19937_64 rng(1234);
  int nonzero = 0, missing = 0, compared = 0;
  for (Compatibility mode : {Compatibility::Partial, Compatibility::Full}) {
    for (int k = 0; k < 150; ++k) {
      auto [a, b] = random_pair(rng, profile.limits());
      const std::vector<Footprint> fps = compute_footprints(profile, {a, b}, grid, true, 1);
      const DelayMatrix d = pairwise_delays(fps, mode);
      for (auto [i, j] : {std::pair{0, 1}, std::pair{1, 0}}) {
        const auto reference = brute_force_delay(fps[i], fps[j], grid, mode);
        ++compared;
        if (!reference) {
          ++missing;
          EXPECT_FALSE(d.exists(i, j)) << "pair " << k << " (" << i << "," << j << ") mode " << to_string(mode);
        } else {
          ASSERT_TRUE(d.exists(i, j)) << "pair " << k << " mode " << to_string(mode) << " brute force " << *reference;
          EXPECT_EQ(d.at(i, j), *reference) << "pair " << k << " (" << i << "," << j << ") mode " << to_string(mode);
          if (*reference > 0) ++nonzero;
        }
      }
    }
  }
  EXPECT_EQ(compared, 600);
  EXPECT_GT(nonzero, 60);  // the test exercises real delays,
  EXPECT_GT(missing, 10);  // and pairs whose delay does not exist
}

TEST(PairwiseDelays, FullIsAtLeastPartial) {
  const DroneProfile profile = fixtures::test_profile();
  const GridSpec grid(0.1, 0.1);
  std::mt19937_64 rng(99);
  for (int k = 0; k < 60; ++k) {
    auto [a, b] = random_pair(rng, profile.limits());
    const auto fps = compute_footprints(profile, {a, b}, grid, true, 1);
    const DelayMatrix p = pairwise_delays(fps, Compatibility::Partial), f = pairwise_delays(fps, Compatibility::Full);
    for (auto [i, j] : {std::pair{0, 1}, std::pair{1, 0}}) {
      if (!f.exists(i, j)) continue;
      ASSERT_TRUE(p.exists(i, j));
      EXPECT_GE(f.at(i, j), p.at(i, j));
    }
  }
}

namespace {

Formation random_formation(std::mt19937_64& rng, int n, const DroneProfile& profile, const GridSpec& grid) {
  // Start on a ground grid and end on a random lattice subset so no two poses are too close.
  Formation::Points starts(n, 3), goals(n, 3);
  std::vector<Eigen::Vector3d> lattice;
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 8; ++y)
      for (int z = 0; z < 3; ++z) lattice.emplace_back(0.4 * x + 0.2, 0.4 * y + 0.2, 1.0 + 0.9 * z);
  std::shuffle(lattice.begin(), lattice.end(), rng);
  for (int i = 0; i < n; ++i) {
    starts.row(i) = Eigen::Vector3d(0.4 * (i % 8) + 0.2, 0.4 * (i / 8) + 0.2, 0.3).transpose();
    goals.row(i) = lattice[i].transpose();
  }
  return Formation(profile, starts, goals, grid, 1);
}

std::vector<double> seconds(const Schedule& s, double step) {
  std::vector<double> t;
  for (auto k : s.start_steps) t.push_back(k * step);
  return t;
}

std::vector<PolynomialTrajectory> trajectories(const Formation& f) {
  std::vector<PolynomialTrajectory> out;
  for (const auto& m : f.motions()) out.push_back(m.to_polynomial());
  return out;
}

}  // namespace

// Theorem 1: every schedule from Algorithm 1 on the grid's delays gives a valid plan (validated
// independently by reserving every footprint in one reservation grid).
TEST(ScheduleSearch, Theorem1EverySchedulePassesValidation) {
  const DroneProfile profile = fixtures::test_profile();
  const GridSpec grid(0.1, 0.1);
  std::mt19937_64 rng(8);
  int delayed = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const Formation f = random_formation(rng, 12 + trial * 3, profile, grid);
    for (Compatibility mode : {Compatibility::Partial, Compatibility::Full}) {
      for (bool independent : {true, false}) {
        Schedule s;
        try {
          s = f.schedule(mode, ScheduleOptions{50, 3, static_cast<std::uint64_t>(trial), independent, 0.0});
        } catch (const std::runtime_error&) {
          continue;  // no ordering exists for this formation (reported by its own test)
        }
        const ValidationReport r = f.validate(seconds(s, grid.step()), mode);
        EXPECT_TRUE(r.valid) << "trial " << trial << " mode " << to_string(mode) << ": drones "
                             << (r.violations.empty() ? -1 : r.violations[0].drone_a) << ","
                             << (r.violations.empty() ? -1 : r.violations[0].drone_b);
        EXPECT_GE(s.makespan + 1e-9, s.lower_bound);
        for (auto k : s.start_steps) delayed += k > 0;
      }
    }
  }
  EXPECT_GT(delayed, 10);  // schedules really had to delay drones
}

// With exactly refined delays, Theorem 1 still holds in continuous time: an independent check that
// samples the exact buffers every millisecond finds no clash, and makespans never get worse.
TEST(ScheduleSearch, RefinedDelaysGiveValidShorterPlans) {
  const DroneProfile profile = fixtures::test_profile();
  const GridSpec grid(0.1, 0.1);
  std::mt19937_64 rng(12);
  double refined_total = 0.0, grid_total = 0.0;
  int lowered = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const Formation f = random_formation(rng, 14 + 2 * trial, profile, grid);
    for (Compatibility mode : {Compatibility::Partial, Compatibility::Full}) {
      const DelayMatrix coarse = f.delays(mode), fine = f.delays(mode, 0.02);
      for (int i = 0; i < f.size(); ++i)
        for (int j = 0; j < f.size(); ++j) {
          if (!coarse.exists(i, j)) continue;
          ASSERT_TRUE(fine.exists(i, j));
          EXPECT_LE(fine.at(i, j), coarse.at(i, j));
          lowered += fine.at(i, j) < coarse.at(i, j);
        }
      Schedule a, b;
      try {
        a = f.schedule(mode, ScheduleOptions{100, 4, 1, true, 0.02});
        b = f.schedule(mode, ScheduleOptions{100, 4, 1, true, 0.0});
      } catch (const std::runtime_error&) {
        continue;
      }
      const auto t = seconds(a, grid.step());
      const ValidationReport exact = validate_continuous(profile, trajectories(f), t, 0.001, mode, false);
      EXPECT_TRUE(exact.valid) << "trial " << trial << " mode " << to_string(mode);
      EXPECT_TRUE(f.validate(t, mode, 0.02).valid);
      refined_total += a.makespan;
      grid_total += b.makespan;
    }
  }
  EXPECT_GT(lowered, 20);  // the grid really over-estimates some delays
  EXPECT_LE(refined_total, grid_total + 1e-9);
}

TEST(ScheduleSearch, SynchronousStartOfCrossingDronesIsInvalid) {
  // Validation is not trivially true: two drones swapping places at the same time collide.
  const DroneProfile profile = fixtures::test_profile();
  const GridSpec grid(0.1, 0.1);
  Formation::Points s(2, 3), g(2, 3);
  s << 0, 0, 1, 2, 0.3, 1;
  g << 2, 0.3, 1, 0, 0, 1;
  const Formation f(profile, s, g, grid, 1);
  const ValidationReport r = f.validate({0.0, 0.0}, Compatibility::Partial);
  EXPECT_FALSE(r.valid);
  ASSERT_FALSE(r.violations.empty());
  EXPECT_EQ(r.violations[0].drone_a, 0);
  EXPECT_EQ(r.violations[0].drone_b, 1);
  EXPECT_GT(r.violations[0].time, 0.5);
}

TEST(ScheduleSearch, HeadOnOnOneLineNamesTheBlockingPair) {
  const DroneProfile profile = fixtures::test_profile();
  const GridSpec grid(0.1, 0.1);
  Formation::Points s(3, 3), g(3, 3);
  s << 0, 0, 1, 3, 0, 1, 0, 2, 1;
  g << 3, 0, 1, 0, 0, 1, 1, 2, 1;  // drones 0 and 1 swap along one line; drone 2 is free
  const Formation f(profile, s, g, grid, 1);
  try {
    f.schedule(Compatibility::Partial, ScheduleOptions{});
    FAIL() << "expected a blocking-pair error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("drones 0 and 1"), std::string::npos) << e.what();
  }
}

TEST(ScheduleSearch, SameSeedSameSchedule) {
  const DroneProfile profile = fixtures::test_profile();
  const GridSpec grid(0.1, 0.1);
  std::mt19937_64 rng(4);
  const Formation f = random_formation(rng, 20, profile, grid);
  const Schedule a = f.schedule(Compatibility::Partial, ScheduleOptions{100, 4, 17, true, 0.02});
  const Schedule b = f.schedule(Compatibility::Partial, ScheduleOptions{100, 4, 17, true, 0.02});
  EXPECT_EQ(a.start_steps, b.start_steps);
  EXPECT_EQ(a.order, b.order);
}

TEST(ScheduleSearch, IndependentPairsNeverWorseThanPaperFormula) {
  const DroneProfile profile = fixtures::test_profile();
  const GridSpec grid(0.1, 0.1);
  std::mt19937_64 rng(6);
  const Formation f = random_formation(rng, 24, profile, grid);
  const DelayMatrix d = f.delays(Compatibility::Partial);
  std::vector<int> order(24);
  for (int trial = 0; trial < 20; ++trial) {
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<std::int64_t> a, b;
    try {
      a = schedule_from_order(d, order, true);
      b = schedule_from_order(d, order, false);
    } catch (const std::invalid_argument&) {
      continue;  // this random order breaks a must-precede relation
    }
    for (int i = 0; i < 24; ++i) EXPECT_LE(a[i], b[i]);
  }
}
