// Shift clashes: the broad-phase answer equals scanning both whole flights at every shift.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "windres/schedule/shift_clashes.hpp"

using namespace windres;

namespace {

// Flights that interact often (a small box, some stacked), straight or through a waypoint.
IntervalTrack random_track(std::mt19937_64& rng, const DroneProfile& profile, double interval, double step) {
  auto p = [&] { return fixtures::random_point(rng, 1.5, 1.5, 0.5, 2.0); };
  if (rng() % 3 == 0) {
    const WaypointPath path = WaypointPath::step_aligned({p(), p(), p()}, profile.limits(), step);
    return IntervalTrack(profile, path, interval);
  }
  return IntervalTrack(profile, StraightLineMotion(p(), p(), profile.limits()), interval);
}

}  // namespace

TEST(ShiftClashes, EqualScanningEveryShift) {
  const DroneProfile profile = fixtures::test_profile();
  const double step = 0.1;
  const ExactPairCheck check(profile, 0.02, step);
  std::mt19937_64 rng(99);
  int clashing = 0, clear = 0;
  for (Compatibility mode : {Compatibility::Partial, Compatibility::Full}) {
    for (int trial = 0; trial < 120; ++trial) {
      const IntervalTrack a = random_track(rng, profile, check.interval(), step);
      const IntervalTrack b = random_track(rng, profile, check.interval(), step);
      const TrackBoxes ba(check, a, mode), bb(check, b, mode);
      const ShiftClashes clashes(check, a, ba, b, bb, mode);
      const std::int64_t limit = a.count() / check.intervals_per_step() + 3;
      for (std::int64_t m = 0; m <= limit; ++m) {
        const bool scanned = check.clash_at_shift(a, b, m, mode);
        EXPECT_EQ(clashes.at(m), scanned) << "trial " << trial << " shift " << m << " mode " << to_string(mode);
        scanned ? ++clashing : ++clear;
      }
    }
  }
  // The random pairs must exercise both answers.
  EXPECT_GT(clashing, 500);
  EXPECT_GT(clear, 500);
}

TEST(ShiftClashes, RefinedDelayIsTheLeastClearShiftAboveEveryClash) {
  const DroneProfile profile = fixtures::test_profile();
  const double step = 0.1;
  const ExactPairCheck check(profile, 0.02, step);
  std::mt19937_64 rng(7);
  int nonzero = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const Compatibility mode = trial % 2 ? Compatibility::Full : Compatibility::Partial;
    const IntervalTrack a = random_track(rng, profile, check.interval(), step);
    const IntervalTrack b = random_track(rng, profile, check.interval(), step);
    const TrackBoxes ba(check, a, mode), bb(check, b, mode);
    const std::int64_t d = refine_pair_delay(check, a, ba, b, bb, DelayMatrix::kNone, step, mode);
    if (d == DelayMatrix::kNone) continue;
    if (d > 0) {
      ++nonzero;
      EXPECT_TRUE(check.clash_at_shift(a, b, d - 1, mode)) << "trial " << trial;
    }
    for (std::int64_t m = d; m < d + 40; ++m) EXPECT_FALSE(check.clash_at_shift(a, b, m, mode)) << "trial " << trial;
  }
  EXPECT_GT(nonzero, 20);
}
