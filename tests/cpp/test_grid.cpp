// Reservation grid: reservation semantics, both cell stores, exact cell tests, conservative footprints.
#include <gtest/gtest.h>

#include <unordered_map>

#include "test_support.hpp"
#include "windres/grid/footprint.hpp"
#include "windres/grid/reservation_grid.hpp"

using namespace windres;
using K = ReservationKind;
using S = ReservationStatus;

namespace {
const char* name(K k) {
  return k == K::Exclusive ? "exclusive" : k == K::NonExclusive ? "non-exclusive" : "wind-record";
}
}  // namespace

// docs/architecture.md section 2: exclusive succeeds iff no other drone holds any reservation of the tile;
// non-exclusive iff no other drone holds it exclusively; a wind record never blocks and reports
// another drone's exclusive tile inside it.
TEST(Reservation, SemanticsTable) {
  struct Row {
    K existing;
    K requested;
    S other_drone;
  };
  const Row table[] = {
      {K::Exclusive, K::Exclusive, S::Conflict},   {K::Exclusive, K::NonExclusive, S::Conflict},
      {K::Exclusive, K::WindRecord, S::WindEntry}, {K::NonExclusive, K::Exclusive, S::Conflict},
      {K::NonExclusive, K::NonExclusive, S::Ok},   {K::NonExclusive, K::WindRecord, S::Ok},
      {K::WindRecord, K::Exclusive, S::WindEntry}, {K::WindRecord, K::NonExclusive, S::Ok},
      {K::WindRecord, K::WindRecord, S::Ok},
  };
  const GridSpec spec(0.1, 0.1);
  const octomap::OcTreeKey cell = spec.key_of({1.0, 1.0, 1.0});
  for (const Row& row : table) {
    for (bool same_drone : {false, true}) {
      ReservationGrid grid(spec);
      ASSERT_EQ(grid.reserve_tile(cell, 5, 0, row.existing).status, S::Ok);
      const int drone = same_drone ? 0 : 1;
      const ReservationResult r = grid.reserve_tile(cell, 5, drone, row.requested);
      const S expected = same_drone ? S::Ok : row.other_drone;
      EXPECT_EQ(r.status, expected) << name(row.existing) << " then " << name(row.requested)
                                    << (same_drone ? " (same drone)" : "");
      if (expected != S::Ok) {
        EXPECT_EQ(r.other, 0);
        EXPECT_EQ(r.step, 5);
      }
      // Another step or another cell never clashes.
      EXPECT_EQ(grid.reserve_tile(cell, 6, 2, row.requested).status, S::Ok);
      EXPECT_EQ(grid.reserve_tile(spec.key_of({1.15, 1.0, 1.0}), 5, 3, row.requested).status, S::Ok);
    }
  }
}

TEST(Reservation, ConflictIsNotStoredAndWindEntryIs) {
  const GridSpec spec(0.1, 0.1);
  ReservationGrid grid(spec);
  const auto c = spec.key_of({0, 0, 1});
  ASSERT_EQ(grid.reserve(c, 0, 10, 0, K::Exclusive).status, S::Ok);
  const auto r = grid.reserve(c, 8, 20, 1, K::Exclusive);
  EXPECT_EQ(r.status, S::Conflict);
  EXPECT_EQ(r.other, 0);
  EXPECT_EQ(r.step, 8);
  // The rejected run was not stored: drone 2 may take steps 11..20.
  EXPECT_EQ(grid.reserve(c, 11, 20, 2, K::Exclusive).status, S::Ok);
  ASSERT_EQ(grid.reserve(c, 30, 40, 3, K::WindRecord).status, S::Ok);
  const auto e = grid.reserve(c, 35, 35, 4, K::Exclusive);
  EXPECT_EQ(e.status, S::WindEntry);
  EXPECT_EQ(e.other, 3);
  EXPECT_EQ(e.entering, 4);
  EXPECT_EQ(grid.reserve(c, 35, 35, 5, K::NonExclusive).status, S::Conflict);  // drone 4 holds it now
}

TEST(Reservation, HashAndOctreeStoresAgree) {
  const GridSpec spec(0.1, 0.1);
  ReservationGrid hash(spec);
  OctreeReservationGrid tree(spec);
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> cell(0, 7), step(0, 30), drone(0, 5), kind(0, 2);
  for (int k = 0; k < 5000; ++k) {
    const auto key = spec.key_of({cell(rng) * 0.1 + 0.05, cell(rng) * 0.1 + 0.05, cell(rng) * 0.1 + 0.05});
    const int s = step(rng);
    const int d = drone(rng);
    const K kd = static_cast<K>(kind(rng));
    const auto a = hash.reserve(key, s, s + 2, d, kd);
    const auto b = tree.reserve(key, s, s + 2, d, kd);
    ASSERT_EQ(a.status, b.status) << k;
    ASSERT_EQ(a.other, b.other) << k;
  }
  EXPECT_EQ(hash.cell_count(), tree.cell_count());
  EXPECT_EQ(hash.cell_count(), 512u);
}

TEST(GridSpec, UsesOctomapKeyConvention) {
  const GridSpec spec(0.1, 0.2);
  const auto k = spec.key_of({0.05, -0.05, 1.23});
  EXPECT_EQ(k[0], 32768);
  EXPECT_EQ(k[1], 32767);
  EXPECT_EQ(k[2], 32768 + 12);
  EXPECT_NEAR(spec.cell_center(k).z(), 1.25, 1e-12);
  EXPECT_EQ(spec.step_floor(0.39), 1);
  EXPECT_EQ(spec.step_ceil(0.41), 3);
  EXPECT_THROW(GridSpec(0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(spec.key_of({1e6, 0, 0}), std::invalid_argument);
}

TEST(SweptCylinder, ExactAgainstDenseSampling) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  const double r = 0.1, zlo = -0.06, zhi = 0.06;
  const Eigen::Vector3d lo(0.0, 0.0, 0.0), hi(0.1, 0.1, 0.1);
  int hits = 0, misses = 0, grazing = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const bool exact = swept_cylinder_overlaps_box(a, b, r, zlo, zhi, lo, hi);
    // The cylinder at one centre c overlaps the box iff the z ranges meet and c is within r of the
    // box's xy rectangle; sample the centre densely along the segment.
    bool sampled = false;
    for (int s = 0; s <= 2000 && !sampled; ++s) {
      const Eigen::Vector3d c = a + (b - a) * (s / 2000.0);
      const bool z_meet = c.z() + zlo <= hi.z() && c.z() + zhi >= lo.z();
      const double dx = std::max({lo.x() - c.x(), 0.0, c.x() - hi.x()});
      const double dy = std::max({lo.y() - c.y(), 0.0, c.y() - hi.y()});
      sampled = z_meet && std::hypot(dx, dy) <= r;
    }
    if (sampled) EXPECT_TRUE(exact) << "exact test missed an overlap, case " << k;
    if (exact && !sampled) ++grazing;  // overlap thinner than the sampling step
    exact ? ++hits : ++misses;
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 100);
  EXPECT_LT(grazing, 10);
}

namespace {

bool footprint_covers(const std::unordered_map<PackedCell, std::vector<StepRun>>& index, PackedCell c,
                      std::int64_t step) {
  auto it = index.find(c);
  if (it == index.end()) return false;
  for (const auto& r : it->second)
    if (r.first <= step && step <= r.last) return true;
  return false;
}

std::unordered_map<PackedCell, std::vector<StepRun>> index_runs(const std::vector<StepRun>& runs) {
  std::unordered_map<PackedCell, std::vector<StepRun>> out;
  for (const auto& r : runs) out[r.cell].push_back(r);
  return out;
}

}  // namespace

// Dense continuous sampling of the buffers (hover before, flight, hover after) never leaves the
// footprint of the step containing the sample time.
TEST(Footprint, ConservativeUnderDenseSampling) {
  const DroneProfile profile = fixtures::test_profile();
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (double cell : {0.1, 0.17}) {
    for (double dt : {0.1, 0.25}) {
      const GridSpec grid(cell, dt);
      for (int f = 0; f < 12; ++f) {
        const StraightLineMotion m(fixtures::random_point(rng, 3, 3), fixtures::random_point(rng, 3, 3),
                                   profile.limits());
        const Footprint fp = compute_footprint(profile, m, grid, true);
        const auto safety = index_runs(fp.safety), wind = index_runs(fp.wind);
        ASSERT_EQ(fp.flight_steps, grid.step_ceil(m.duration()));
        for (double t = -0.5; t <= m.duration() + 0.5; t += 0.001) {
          const std::int64_t step = t < 0.0 ? -1 : grid.step_floor(t);
          const Eigen::Vector3d p = m.position(t < 0 ? 0.0 : t);
          const Eigen::Vector3d v = t < 0 ? Eigen::Vector3d::Zero() : m.velocity(t);
          const double s = profile.stopping_distance(v);
          const Eigen::Vector3d dir = v.norm() > 0 ? Eigen::Vector3d(v / v.norm()) : Eigen::Vector3d::Zero();
          const VerticalSolid wind_shape = profile.wind_shape(v.norm());
          for (int q = 0; q < 4; ++q) {
            const Eigen::Vector3d centre = p + dir * (s * u01(rng));
            const double ang = 6.283185307 * u01(rng);
            // Safety cylinder: a point on its boundary (the worst case for coverage).
            const double z = (u01(rng) - 0.5) * profile.safety_height();
            const Eigen::Vector3d ps = centre + Eigen::Vector3d(profile.safety_radius() * std::cos(ang),
                                                                profile.safety_radius() * std::sin(ang), z);
            ASSERT_TRUE(footprint_covers(safety, pack(grid.key_of(ps)), step)) << "safety point missed at t=" << t;
            // Wind shape: a point on its surface at a random height.
            const double zw = wind_shape.z_min() + (wind_shape.z_max() - wind_shape.z_min()) * u01(rng);
            const double rw = wind_shape.radius_at(zw);
            if (rw > 0.0) {
              const Eigen::Vector3d pw = centre + Eigen::Vector3d(rw * std::cos(ang), rw * std::sin(ang), zw);
              ASSERT_TRUE(footprint_covers(wind, pack(grid.key_of(pw)), step)) << "wind point missed at t=" << t;
            }
          }
        }
      }
    }
  }
}

TEST(Footprint, HoverRunsAreOpenEnded) {
  const DroneProfile profile = fixtures::test_profile();
  const GridSpec grid(0.1, 0.1);
  const StraightLineMotion m({1, 1, 1.5}, {3, 1, 1.5}, profile.limits());
  const Footprint fp = compute_footprint(profile, m, grid, true);
  const auto start_cell = pack(grid.key_of({1, 1, 1.5})), goal_cell = pack(grid.key_of({3, 1, 1.5}));
  bool start_open = false, goal_open = false;
  for (const auto& r : fp.safety) {
    if (r.cell == start_cell && r.first == StepRun::kBeforeStart) start_open = true;
    if (r.cell == goal_cell && r.last == StepRun::kAfterArrival) goal_open = true;
  }
  EXPECT_TRUE(start_open);
  EXPECT_TRUE(goal_open);
  // A drone that does not move occupies its cells forever.
  const Footprint still =
      compute_footprint(profile, StraightLineMotion({1, 1, 1}, {1, 1, 1}, profile.limits()), grid, false);
  ASSERT_FALSE(still.safety.empty());
  for (const auto& r : still.safety) {
    EXPECT_EQ(r.first, StepRun::kBeforeStart);
    EXPECT_EQ(r.last, StepRun::kAfterArrival);
  }
}

// A sampled (curved) flight: dense sampling of its piecewise-linear path and of the buffers around
// it never leaves the footprint.
TEST(Footprint, SampledFlightIsConservative) {
  const DroneProfile profile = fixtures::test_profile();
  const GridSpec grid(0.1, 0.1);
  const double h = 0.02;
  std::vector<Eigen::Vector3d> samples;
  for (int k = 0; k <= 150; ++k) {  // a 3 s arc that sinks and recovers
    const double t = k * h;
    samples.emplace_back(0.8 * t, 0.3 * std::sin(1.5 * t), 1.5 - 0.15 * std::sin(3.14159 * t / 3.0));
  }
  const Footprint fp = compute_footprint_sampled(profile, samples, h, grid, true);
  const auto safety = index_runs(fp.safety), wind = index_runs(fp.wind);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (double t = -0.3; t <= 3.3; t += 0.001) {
    const std::int64_t step = t < 0.0 ? -1 : static_cast<std::int64_t>(std::floor(t / grid.step()));
    const double u = std::clamp(t / h, 0.0, 150.0);
    const std::size_t j = std::min<std::size_t>(static_cast<std::size_t>(u), 149);
    const Eigen::Vector3d v =
        (t < 0.0 || t > 3.0) ? Eigen::Vector3d::Zero() : Eigen::Vector3d((samples[j + 1] - samples[j]) / h);
    const Eigen::Vector3d p = samples[j] + (samples[j + 1] - samples[j]) * (u - j);
    const double s = profile.stopping_distance(v);
    const Eigen::Vector3d dir = v.norm() > 0 ? Eigen::Vector3d(v / v.norm()) : Eigen::Vector3d::Zero();
    const VerticalSolid ws = profile.wind_shape(v.norm());
    for (int q = 0; q < 3; ++q) {
      const Eigen::Vector3d c = p + dir * (s * u01(rng));
      const double ang = 6.283185307 * u01(rng);
      const Eigen::Vector3d ps =
          c + Eigen::Vector3d(profile.safety_radius() * std::cos(ang), profile.safety_radius() * std::sin(ang),
                              (u01(rng) - 0.5) * profile.safety_height());
      ASSERT_TRUE(footprint_covers(safety, pack(grid.key_of(ps)), step)) << "t=" << t;
      const double zw = ws.z_min() + (ws.z_max() - ws.z_min()) * u01(rng);
      const Eigen::Vector3d pw =
          c + Eigen::Vector3d(ws.radius_at(zw) * std::cos(ang), ws.radius_at(zw) * std::sin(ang), zw);
      ASSERT_TRUE(footprint_covers(wind, pack(grid.key_of(pw)), step)) << "t=" << t;
    }
  }
}
