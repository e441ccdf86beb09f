// Exact buffer geometry: analytic swept cylinders, swept polytopes, FCL cross-check.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_support.hpp"
#include "windres/geometry/buffer_geometry.hpp"

using namespace windres;

namespace {

// Cylinders at two fixed centres overlap iff their z ranges meet and the axes are within r1 + r2.
bool static_overlap(const SweptFrustum& x, const Eigen::Vector3d& cx, const SweptFrustum& y,
                    const Eigen::Vector3d& cy) {
  const bool z =
      cx.z() + x.shape.z_bottom <= cy.z() + y.shape.z_top && cy.z() + y.shape.z_bottom <= cx.z() + x.shape.z_top;
  return z && std::hypot(cx.x() - cy.x(), cx.y() - cy.y()) <= x.shape.r_top + y.shape.r_top;
}

SweptFrustum random_swept(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale), r(0.05, 0.15), h(0.05, 0.2);
  const double radius = r(rng), height = h(rng);
  return SweptFrustum{
      Frustum{-height / 2, height / 2, radius, radius}, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}};
}

}  // namespace

TEST(SweptCylinders, AnalyticMatchesDenseSampling) {
  std::mt19937_64 rng(3);
  int overlaps = 0, separate = 0, unresolved = 0;
  for (int k = 0; k < 2000; ++k) {
    const SweptFrustum x = random_swept(rng, 0.4), y = random_swept(rng, 0.4);
    bool sampled = false;
    for (int s = 0; s <= 60 && !sampled; ++s)
      for (int t = 0; t <= 60 && !sampled; ++t)
        sampled = static_overlap(x, x.a + (x.b - x.a) * (s / 60.0), y, y.a + (y.b - y.a) * (t / 60.0));
    const bool exact = swept_cylinders_overlap(x, y);
    if (sampled) EXPECT_TRUE(exact) << "analytic test missed a sampled overlap, case " << k;
    if (exact && !sampled) {
      // Thinner than the coarse grid: a 1500 x 1500 grid must find it (no false positives).
      ++unresolved;
      bool fine = false;
      for (int s = 0; s <= 1500 && !fine; ++s)
        for (int t = 0; t <= 1500 && !fine; ++t)
          fine = static_overlap(x, x.a + (x.b - x.a) * (s / 1500.0), y, y.a + (y.b - y.a) * (t / 1500.0));
      EXPECT_TRUE(fine) << "analytic test reports an overlap that dense sampling cannot find, case " << k;
    }
    exact ? ++overlaps : ++separate;
  }
  EXPECT_GT(overlaps, 200);
  EXPECT_GT(separate, 200);
  EXPECT_LT(unresolved, 40);
}

TEST(Polytope, SweptPrismIsConvexWithOutwardFaces) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const Polytope p = sweep(frustum_polytope(Frustum{-0.3, 0.05, 0.1, 0.2}, {0, 0, 0}, 16), {u(rng), u(rng), u(rng)});
    for (const auto& face : p.faces) {
      ASSERT_GE(face.size(), 3u);
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < face.size(); ++i) {
        const auto& a = p.vertices[face[i]];
        const auto& b = p.vertices[face[(i + 1) % face.size()]];
        n += a.cross(b);
      }
      ASSERT_GT(n.norm(), 1e-12);
      n.normalize();
      const Eigen::Vector3d& o = p.vertices[face[0]];
      for (const auto& v : p.vertices) EXPECT_LE(n.dot(v - o), 1e-9) << "vertex in front of a face, case " << k;
    }
  }
}

TEST(BufferShape, FclAgreesWithAnalyticOnSafetyBuffers) {
  const DroneProfile profile = fixtures::test_profile();
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-0.5, 0.5), v(-1.0, 1.0);
  int hits = 0, misses = 0;
  for (int k = 0; k < 1500; ++k) {
    const Eigen::Vector3d pa(u(rng), u(rng), u(rng)), pb(u(rng), u(rng), u(rng));
    const Eigen::Vector3d va(v(rng), v(rng), 0.5 * v(rng)), vb(v(rng), v(rng), 0.5 * v(rng));
    const BufferShape a = BufferShape::safety(profile, pa, va, 64), b = BufferShape::safety(profile, pb, vb, 64);
    const bool analytic = a.overlaps(b);
    const bool fcl = a.overlaps_fcl(b);
    if (analytic) EXPECT_TRUE(fcl) << "FCL polytopes must be a superset, case " << k;
    if (!analytic && fcl) {
      // Only allowed within the 64-gon's 0.12 % radius excess: cylinders 1 % wider must overlap.
      SweptFrustum x = a.parts()[0], y = b.parts()[0];
      x.shape.r_top = x.shape.r_bottom = 1.01 * x.shape.r_top;
      y.shape.r_top = y.shape.r_bottom = 1.01 * y.shape.r_top;
      EXPECT_TRUE(swept_cylinders_overlap(x, y)) << "FCL reports an overlap far from any real one, case " << k;
    }
    analytic ? ++hits : ++misses;
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 100);
}

TEST(BufferShape, CylinderVerdictsAgreeWithFclOnWindBuffers) {
  // overlaps() settles most safety-vs-wind pairs by the cylinders inside and around FCL's
  // polytopes; it must say what FCL says, also where the drones are near each other and moving.
  const DroneProfile profile = fixtures::test_profile();
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> across(-0.6, 0.6), below(-1.4, 0.4), v(-1.0, 1.0);
  int hits = 0, misses = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d upper(0.0, 0.0, 2.0), lower(across(rng), across(rng), 2.0 + below(rng));
    const Eigen::Vector3d vu = k % 3 == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(v(rng), v(rng), 0.5 * v(rng));
    const Eigen::Vector3d vl(v(rng), v(rng), 0.5 * v(rng));
    const BufferShape wind = BufferShape::wind(profile, upper, vu), safety = BufferShape::safety(profile, lower, vl);
    const bool fcl = safety.overlaps_fcl(wind);
    EXPECT_EQ(safety.overlaps(wind), fcl) << "case " << k;
    EXPECT_EQ(wind.overlaps(safety), fcl) << "case " << k;
    fcl ? ++hits : ++misses;
  }
  EXPECT_GT(hits, 300);
  EXPECT_GT(misses, 300);
  // Beside each part's widest ring, towards a corner of both 32-gons (they reach past the circles there).
  const Eigen::Vector3d upper(0.0, 0.0, 2.0),
      corner(std::cos(std::numbers::pi / 16), std::sin(std::numbers::pi / 16), 0);
  const BufferShape wind = BufferShape::wind(profile, upper, Eigen::Vector3d::Zero());
  const double r_safety = BufferShape::safety(profile, upper, Eigen::Vector3d::Zero()).parts()[0].shape.r_top;
  int grazing = 0;
  for (const SweptFrustum& part : wind.parts()) {
    const double z = part.shape.r_bottom >= part.shape.r_top ? part.shape.z_bottom : part.shape.z_top;
    for (int i = 0; i <= 40; ++i) {
      const double across = (0.99 + 0.0005 * i) * (part.shape.max_radius() + r_safety);
      const Eigen::Vector3d lower = upper + across * corner + Eigen::Vector3d(0, 0, z);
      const BufferShape safety = BufferShape::safety(profile, lower, Eigen::Vector3d::Zero());
      const bool fcl = safety.overlaps_fcl(wind);
      EXPECT_EQ(safety.overlaps(wind), fcl) << "beside the ring at z " << z << ", " << across << " m across";
      grazing += fcl && across > part.shape.max_radius() + r_safety;
    }
  }
  EXPECT_GT(grazing, 0) << "no case where only the polygons overlap";
}

TEST(BufferShape, WindBufferBelowNotBeside) {
  const DroneProfile profile = fixtures::test_profile();
  const BufferShape upper_wind = BufferShape::wind(profile, {0, 0, 2.0}, Eigen::Vector3d::Zero());
  // A drone 0.4 m below is in the wind; one 0.4 m to the side or 0.4 m above is not.
  EXPECT_TRUE(BufferShape::safety(profile, {0, 0, 1.6}, Eigen::Vector3d::Zero()).overlaps(upper_wind));
  EXPECT_FALSE(BufferShape::safety(profile, {0.4, 0, 2.0}, Eigen::Vector3d::Zero()).overlaps(upper_wind));
  EXPECT_FALSE(BufferShape::safety(profile, {0, 0, 2.4}, Eigen::Vector3d::Zero()).overlaps(upper_wind));
  // Far below the wind shape's reach it is clear again.
  EXPECT_FALSE(BufferShape::safety(profile, {0, 0, 0.2}, Eigen::Vector3d::Zero()).overlaps(upper_wind));
}
