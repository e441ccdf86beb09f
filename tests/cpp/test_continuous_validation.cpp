// Continuous-time validation: each pair's first clash, the same whichever number of threads shares the instants.
#include <gtest/gtest.h>

#include <algorithm>

#include "test_support.hpp"
#include "windres/grid/continuous_validation.hpp"

using namespace windres;

namespace {

std::vector<std::tuple<int, int, double, bool>> clashes(const std::vector<Violation>& found) {
  std::vector<std::tuple<int, int, double, bool>> out;
  for (const Violation& v : found) out.emplace_back(v.drone_a, v.drone_b, v.time, v.wind);
  return out;
}

}  // namespace

TEST(ContinuousValidation, SameReportForEveryThreadCount) {
  const DroneProfile profile = fixtures::test_profile();
  std::mt19937_64 rng(7);
  std::vector<PolynomialTrajectory> flights;
  std::vector<double> starts;
  // Crossing flights in a small box, started at once: many pairs clash, at many different times.
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector3d a = fixtures::random_point(rng, 1.2, 1.2, 0.5, 1.5);
    const Eigen::Vector3d b = fixtures::random_point(rng, 1.2, 1.2, 0.5, 1.5);
    flights.push_back(StraightLineMotion(a, b, profile.limits()).to_polynomial());
    starts.push_back(0.1 * (i % 5));
  }
  for (Compatibility mode : {Compatibility::Partial, Compatibility::Full}) {
    const ValidationReport one = validate_continuous(profile, flights, starts, 0.01, mode, true, 1);
    ASSERT_FALSE(one.valid);
    ASSERT_GT(one.violations.size(), 3u);
    for (int threads : {2, 3, 8}) {
      const ValidationReport many = validate_continuous(profile, flights, starts, 0.01, mode, true, threads);
      EXPECT_EQ(clashes(many.violations), clashes(one.violations)) << threads << " threads";
      EXPECT_EQ(clashes(many.wind_entries), clashes(one.wind_entries)) << threads << " threads";
    }
    // Each pair's clash is its earliest: the pair alone, on the same instants, clashes first then.
    for (const Violation& v : one.violations) {
      const std::vector<PolynomialTrajectory> pair{flights[v.drone_a], flights[v.drone_b]};
      const ValidationReport alone =
          validate_continuous(profile, pair, {starts[v.drone_a], starts[v.drone_b]}, 0.01, mode, true, 2);
      const auto same = [&](const Violation& w) { return w.drone_a == 0 && w.drone_b == 1 && w.wind == v.wind; };
      const auto match = std::find_if(alone.violations.begin(), alone.violations.end(), same);
      ASSERT_NE(match, alone.violations.end()) << v.drone_a << "-" << v.drone_b;
      EXPECT_DOUBLE_EQ(match->time, v.time) << v.drone_a << "-" << v.drone_b;
    }
  }
}
