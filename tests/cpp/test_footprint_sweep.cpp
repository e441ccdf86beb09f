// The faster footprint cells and the sorted sweep of validation against their plain versions: the
// distance formula tested on every cell, and the reservation grid (validate_footprints_reference).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "test_support.hpp"
#include "windres/grid/formation_footprints.hpp"
#include "windres/grid/plan_validation.hpp"

using namespace windres;

namespace {

// swept_cylinder_overlaps_box as first written: the z clip, then distances compared with r.
bool plain_overlap(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, double z_lo, double z_hi,
                   const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const double zmin = lo.z() - z_hi, zmax = hi.z() - z_lo;
  double s0 = 0.0, s1 = 1.0;
  const double dz = b.z() - a.z();
  if (std::abs(dz) < 1e-15) {
    if (a.z() < zmin || a.z() > zmax) return false;
  } else {
    double u0 = (zmin - a.z()) / dz, u1 = (zmax - a.z()) / dz;
    if (u0 > u1) std::swap(u0, u1);
    s0 = std::max(s0, u0);
    s1 = std::min(s1, u1);
    if (s0 > s1) return false;
  }
  const Eigen::Vector2d p0 = (a + s0 * (b - a)).head<2>(), p1 = (a + s1 * (b - a)).head<2>();
  const Eigen::Vector2d rlo = lo.head<2>(), rhi = hi.head<2>();
  double t0 = 0.0, t1 = 1.0;
  bool crosses = true;
  const Eigen::Vector2d d = p1 - p0;
  for (int ax = 0; ax < 2 && crosses; ++ax) {
    if (std::abs(d[ax]) < 1e-15) {
      crosses = !(p0[ax] < rlo[ax] || p0[ax] > rhi[ax]);
      continue;
    }
    double u0 = (rlo[ax] - p0[ax]) / d[ax], u1 = (rhi[ax] - p0[ax]) / d[ax];
    if (u0 > u1) std::swap(u0, u1);
    t0 = std::max(t0, u0);
    t1 = std::min(t1, u1);
    crosses = t0 <= t1;
  }
  if (crosses) return true;
  auto to_rect = [&](const Eigen::Vector2d& p) {
    return std::hypot(std::max({rlo.x() - p.x(), 0.0, p.x() - rhi.x()}),
                      std::max({rlo.y() - p.y(), 0.0, p.y() - rhi.y()}));
  };
  auto to_segment = [&](const Eigen::Vector2d& p) {
    const double len2 = d.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp((p - p0).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (p0 + s * d - p).norm();
  };
  double dist = std::min(to_rect(p0), to_rect(p1));
  for (const Eigen::Vector2d& c : {rlo, Eigen::Vector2d(rhi.x(), rlo.y()), rhi, Eigen::Vector2d(rlo.x(), rhi.y())})
    dist = std::min(dist, to_segment(c));
  return dist <= r;
}

// Every cell of the cylinders' key boxes tested against every cylinder.
std::set<PackedCell> plain_cells(const GridSpec& grid, const std::vector<Frustum>& cylinders, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& b) {
  std::set<PackedCell> out;
  for (const Frustum& cyl : cylinders) {
    const double r = cyl.r_top;
    const auto k0 = grid.key_of(a.cwiseMin(b) + Eigen::Vector3d(-r, -r, cyl.z_bottom));
    const auto k1 = grid.key_of(a.cwiseMax(b) + Eigen::Vector3d(r, r, cyl.z_top));
    for (unsigned x = k0[0]; x <= k1[0]; ++x)
      for (unsigned y = k0[1]; y <= k1[1]; ++y)
        for (unsigned z = k0[2]; z <= k1[2]; ++z) {
          const octomap::OcTreeKey k(x, y, z);
          const Eigen::Vector3d lo = grid.cell_min(k), hi = lo + Eigen::Vector3d::Constant(grid.cell_size());
          if (plain_overlap(a, b, r, cyl.z_bottom, cyl.z_top, lo, hi)) out.insert(pack(k));
        }
  }
  return out;
}

// Points on a 5 cm lattice half the time: shows put drones on round coordinates, where a buffer's
// edge often meets a cell's face exactly.
Eigen::Vector3d random_or_lattice(std::mt19937_64& rng) {
  Eigen::Vector3d p = fixtures::random_point(rng, 3.0, 3.0, 0.0, 2.0);
  if (std::uniform_int_distribution<int>(0, 1)(rng)) p = (p / 0.05).array().round().matrix() * 0.05;
  return p;
}

void expect_same(const std::vector<Violation>& got, const std::vector<Violation>& want, const char* what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].drone_a, want[k].drone_a) << what << " " << k;
    EXPECT_EQ(got[k].drone_b, want[k].drone_b) << what << " " << k;
    EXPECT_EQ(got[k].time, want[k].time) << what << " " << k;
    EXPECT_EQ(got[k].place, want[k].place) << what << " " << k;
    EXPECT_EQ(got[k].wind, want[k].wind) << what << " " << k;
  }
}

}  // namespace

TEST(FootprintSweep, OverlapTestMatchesTheDistanceFormula) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  const Eigen::Vector3d lo(0.0, 0.0, 0.0), hi(0.1, 0.1, 0.1);
  int hits = 0;
  for (int k = 0; k < 20000; ++k) {
    Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    if (k % 2) a = (a / 0.05).array().round().matrix() * 0.05, b = (b / 0.05).array().round().matrix() * 0.05;
    const double r = k % 3 ? 0.1 : 0.05 * (1 + k % 4);
    const bool want = plain_overlap(a, b, r, -0.06, 0.06, lo, hi);
    ASSERT_EQ(swept_cylinder_overlaps_box(a, b, r, -0.06, 0.06, lo, hi), want) << "case " << k;
    hits += want;
  }
  EXPECT_GT(hits, 1000);
}

TEST(FootprintSweep, CellsOfSweptCylindersMatchEveryCellTested) {
  const DroneProfile profile = fixtures::test_profile();
  std::mt19937_64 rng(12);
  for (double cell : {0.1, 0.2, 0.25}) {
    const GridSpec grid(cell, 0.1);
    for (int k = 0; k < 60; ++k) {
      const Eigen::Vector3d a = random_or_lattice(rng);
      const Eigen::Vector3d b = k % 5 == 0 ? a : a + 0.3 * (random_or_lattice(rng) - a);
      for (const VerticalSolid& solid : {profile.safety_shape(), profile.wind_shape(0.8)}) {
        const auto cylinders = solid.circumscribing_cylinders(0.5 * cell);
        std::vector<PackedCell> got;
        cells_of_swept_cylinders(grid, cylinders, a, b, got);
        const std::set<PackedCell> got_set(got.begin(), got.end());
        EXPECT_EQ(got_set.size(), got.size()) << "a cell listed twice";
        EXPECT_EQ(got_set, plain_cells(grid, cylinders, a, b)) << "cell " << cell << ", case " << k;
      }
    }
  }
}

TEST(FootprintSweep, SweepReportsWhatTheReservationGridReports) {
  const DroneProfile profile = fixtures::test_profile();
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> start(0.0, 3.0);
  int clashes = 0, entries = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const GridSpec grid(trial % 2 ? 0.2 : 0.1, trial % 3 ? 0.1 : 0.2);
    const int n = 6 + 3 * trial;
    std::vector<StraightLineMotion> motions;
    std::vector<double> starts;
    for (int i = 0; i < n; ++i) {
      motions.emplace_back(random_or_lattice(rng), random_or_lattice(rng), profile.limits());
      // On steps, and (every third trial) between them: a run then touches two global steps.
      starts.push_back(trial % 3 == 2 ? start(rng) : grid.step() * std::floor(start(rng) / grid.step()));
    }
    const std::vector<Footprint> footprints = compute_footprints(profile, motions, grid, true, 1);
    for (Compatibility mode : {Compatibility::Partial, Compatibility::Full}) {
      const ValidationReport want = validate_footprints_reference(footprints, starts, grid, mode);
      for (std::size_t slice_runs : {std::size_t{0}, std::size_t{7}, std::size_t{300}}) {
        const ValidationReport got = validate_footprints(footprints, starts, grid, mode, 2, slice_runs);
        EXPECT_EQ(got.valid, want.valid);
        EXPECT_EQ(got.reservations, want.reservations);
        EXPECT_EQ(got.cells, want.cells);
        expect_same(got.violations, want.violations, "violations");
        expect_same(got.wind_entries, want.wind_entries, "wind entries");
      }
      clashes += static_cast<int>(want.violations.size());
      entries += static_cast<int>(want.wind_entries.size());
    }
  }
  EXPECT_GT(clashes, 50);  // the instances do clash: the comparison is not between empty reports
  EXPECT_GT(entries, 20);
}
