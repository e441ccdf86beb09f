// Motion: trapezoidal straight-line flights and their exact polynomial pieces.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "windres/motion/straight_line_motion.hpp"

using namespace windres;

TEST(StraightLine, RespectsAxisLimitsAndArrives) {
  std::mt19937_64 rng(7);
  const MotionLimits lim{1.0, 0.5, 1.0, 0.5};
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d a = fixtures::random_point(rng), b = fixtures::random_point(rng);
    const StraightLineMotion m(a, b, lim);
    EXPECT_LT((m.position(m.duration()) - b).norm(), 1e-9);
    EXPECT_LT((m.position(0.0) - a).norm(), 1e-12);
    const double h = 1e-4;
    for (double t = 0.0; t < m.duration(); t += m.duration() / 97.0) {
      const Eigen::Vector3d v = m.velocity(t);
      EXPECT_LE(std::hypot(v.x(), v.y()), lim.v_horizontal + 1e-9);
      EXPECT_LE(std::abs(v.z()), lim.v_vertical + 1e-9);
      const Eigen::Vector3d acc = (m.velocity(t + h) - m.velocity(t)) / h;
      if (t + h < m.duration()) {
        EXPECT_LE(std::hypot(acc.x(), acc.y()), lim.a_horizontal + 1e-6);
        EXPECT_LE(std::abs(acc.z()), lim.a_vertical + 1e-6);
      }
    }
  }
}

TEST(StraightLine, ShortFlightIsTriangular) {
  const StraightLineMotion m({0, 0, 1}, {0.2, 0, 1}, MotionLimits{1.0, 0.5, 1.0, 0.5});
  EXPECT_NEAR(m.duration(), 2.0 * std::sqrt(0.2 / 1.0), 1e-12);
  EXPECT_LT(m.profile().peak_speed(), 1.0);
}

TEST(StraightLine, PolynomialReproducesMotion) {
  std::mt19937_64 rng(3);
  for (int k = 0; k < 100; ++k) {
    const StraightLineMotion m(fixtures::random_point(rng), fixtures::random_point(rng),
                               MotionLimits{1.0, 0.5, 1.0, 0.5});
    const PolynomialTrajectory p = m.to_polynomial();
    ASSERT_NEAR(p.duration(), m.duration(), 1e-12);
    ASSERT_LE(p.pieces().size(), 3u);
    for (double t = 0.0; t <= m.duration(); t += 0.013) {
      EXPECT_LT((p.position(t) - m.position(t)).norm(), 1e-9) << t;
      EXPECT_LT((p.velocity(t) - m.velocity(t)).norm(), 1e-9) << t;
    }
  }
}

TEST(StraightLine, ZeroLengthHasNoPieces) {
  const StraightLineMotion m({1, 1, 1}, {1, 1, 1}, MotionLimits{});
  EXPECT_EQ(m.duration(), 0.0);
  EXPECT_TRUE(m.to_polynomial().pieces().empty());
  EXPECT_THROW(StraightLineMotion({NAN, 0, 0}, {0, 0, 0}, MotionLimits{}), std::invalid_argument);
}
