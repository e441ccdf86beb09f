// Geometry: stopping distances, wind-shape fitting, profile checks (paper Sec. IV).
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "windres/geometry/drone_profile.hpp"

using namespace windres;

TEST(StoppingDistance, InterpolatesAndIsMonotoneInSpeed) {
  const auto table = fixtures::synthetic_stopping();
  EXPECT_NEAR(table(1.0, 0.0), 0.1 + 0.25, 1e-12);                         // a table point
  EXPECT_NEAR(table(0.75, 0.0), 0.5 * (table(0.5, 0.0) + table(1.0, 0.0)), 1e-12);  // bilinear
  double prev = 0.0;
  for (double v = 0.0; v < 3.0; v += 0.01) {
    const double s = table(v, -0.7);
    EXPECT_GE(s + 1e-12, prev) << "speed " << v;
    prev = s;
  }
}

TEST(StoppingDistance, EnvelopeCoversNonMonotoneMeasurements) {
  // A measured dip (0.3 m at 1 m/s, 0.2 m at 1.5 m/s) must not shrink the buffer of a faster drone.
  StoppingDistanceTable t({0.0, 1.0, 1.5}, {0.0}, {{0.0}, {0.3}, {0.2}});
  EXPECT_GE(t(1.5, 0.0), 0.3);
}

TEST(StoppingDistance, RejectsBadTables) {
  EXPECT_THROW(StoppingDistanceTable({0.0, 1.0}, {0.0}, {{0.0}}), std::invalid_argument);
  EXPECT_THROW(StoppingDistanceTable({1.0, 0.5}, {0.0}, {{0.0}, {0.0}}), std::invalid_argument);
  EXPECT_THROW(StoppingDistanceTable({0.0, 1.0}, {0.0}, {{0.0}, {-0.1}}), std::invalid_argument);
}

TEST(WindShape, ContainsEveryReadingAboveThresholdAndIsStarShaped) {
  const auto readings = fixtures::synthetic_readings();
  for (double threshold : {0.8, 1.5, 2.5, 3.5}) {
    const VerticalSolid shape = fit_wind_shape(readings, threshold);
    EXPECT_TRUE(shape.is_star_shaped_about_centre()) << threshold;
    int above = 0;
    for (size_t i = 0; i < readings.heights.size(); ++i)
      for (size_t j = 0; j < readings.radii.size(); ++j)
        if (readings.speeds[i][j] > threshold) {
          ++above;
          EXPECT_TRUE(shape.contains(Eigen::Vector3d(readings.radii[j], 0.0, readings.heights[i])))
              << "reading at h=" << readings.heights[i] << " r=" << readings.radii[j] << " threshold " << threshold;
        }
    EXPECT_GT(above, 0);
    // Tight: the fit is far smaller than the bounding cylinder of all readings above threshold.
    EXPECT_LT(shape.volume(), 3.14159 * 0.4 * 0.4 * 1.3);
  }
}

TEST(WindShape, HigherThresholdGivesSmallerShape) {
  const auto readings = fixtures::synthetic_readings();
  EXPECT_GT(fit_wind_shape(readings, 1.0).volume(), fit_wind_shape(readings, 2.0).volume());
  EXPECT_THROW(fit_wind_shape(readings, 100.0), std::invalid_argument);
}

TEST(WindShape, GrowsWithSpeedAsSuperset) {
  const DroneProfile p = fixtures::test_profile();
  const VerticalSolid slow = p.wind_shape(0.0), fast = p.wind_shape(1.0);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int inside = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d q(0.4 * u(rng), 0.4 * u(rng), 1.3 * u(rng) - 0.2);
    if (slow.contains(q)) {
      ++inside;
      EXPECT_TRUE(fast.contains(q));
    }
  }
  EXPECT_GT(inside, 50);
}

TEST(Profile, RejectsSafetySmallerThanBody) {
  auto make = [](double body_radius, MotionLimits limits) {
    return DroneProfile("bad", body_radius, 0.03, 0.1, 0.12, limits, RotorGeometry{}, fixtures::synthetic_stopping(),
                        fixtures::synthetic_readings(), 1.5, 0.3);
  };
  EXPECT_THROW(make(0.2, MotionLimits{}), std::invalid_argument);
  EXPECT_THROW(make(0.05, MotionLimits{-1.0, 0.5, 1.0, 0.5}), std::invalid_argument);
  EXPECT_NO_THROW(make(0.05, MotionLimits{}));
}

TEST(Profile, StoppingDistanceUsesElevation) {
  const DroneProfile p = fixtures::test_profile();
  EXPECT_GT(p.stopping_distance(Eigen::Vector3d(0, 0, -1.0)), p.stopping_distance(Eigen::Vector3d(0, 0, 1.0)));
  EXPECT_DOUBLE_EQ(p.stopping_distance(Eigen::Vector3d::Zero()), 0.0);
}
