// The exact check's first clash of two straight flights with start times: the scan that skips
// still stretches and box-cleared blocks of intervals equals the plain scan of every interval.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "windres/schedule/exact_compatibility.hpp"

using namespace windres;

TEST(ExactFirstClash, SkippingEqualsScanningEveryInterval) {
  const DroneProfile profile = fixtures::test_profile();
  const double interval = 0.02;
  const ExactPairCheck check(profile, interval, 0.1);
  std::mt19937_64 rng(5);
  int clashing = 0, clear = 0;
  for (Compatibility mode : {Compatibility::Partial, Compatibility::Full}) {
    for (int trial = 0; trial < 150; ++trial) {
      // Wide apart or close, starting together or seconds apart (long waits before and between).
      const double room = trial % 3 ? 1.0 : 6.0;
      auto p = [&] { return fixtures::random_point(rng, room, room, 0.5, 2.0); };
      const StraightLineMotion a(p(), p(), profile.limits()), b(p(), p(), profile.limits());
      const long offset_a = static_cast<long>(rng() % 400), offset_b = static_cast<long>(rng() % 400);
      // Start times on the interval grid: the tracks' pieces are the same intervals, scanned in full.
      const double got = check.first_clash(a, offset_a * interval, b, offset_b * interval, mode);
      const double want = check.first_clash(IntervalTrack(profile, a, interval), offset_a,
                                            IntervalTrack(profile, b, interval), offset_b, mode);
      EXPECT_NEAR(got, want, 1e-9) << "trial " << trial;
      (want >= 0.0 ? clashing : clear) += 1;
    }
  }
  EXPECT_GT(clashing, 40);
  EXPECT_GT(clear, 40);
}
