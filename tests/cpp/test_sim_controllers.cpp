// Reactive baselines: BVC cell and projection, IM look-ahead, and their outcomes in built scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "windres/sim/buffered_voronoi.hpp"
#include "windres/sim/controllers.hpp"
#include "windres/sim/intersection_manager.hpp"
#include "windres/sim/simulator.hpp"
#include "sim_fixtures.hpp"

using namespace windres;
using namespace windres::sim;

namespace {
using fixtures::crazyflie;

RunResult run(const std::string& name, std::vector<Eigen::Vector3d> starts, std::vector<Eigen::Vector3d> goals,
              std::map<std::string, double> options = {}) {
  Scenario sc;
  sc.drone = crazyflie();
  sc.starts = std::move(starts);
  sc.goals = std::move(goals);
  SimConfig cfg;
  cfg.wind = false;
  cfg.max_time = 60.0;
  auto ctrl = make_reactive_controller(name, sc.drone, options);
  return simulate(sc, *ctrl, cfg);
}
}  // namespace

TEST(sim_bvc, CellHalfSpacesSeparateTheEllipsoids) {
  BufferedVoronoi bvc(crazyflie(), BufferedVoronoi::Options{});
  std::vector<Eigen::Vector3d> A;
  std::vector<double> b;
  const Eigen::Vector3d self(0, 0, 0), peer(1.0, 0, 0);
  bvc.build_cell(self, {peer}, A, b);
  ASSERT_EQ(A.size(), 7u);
  // Plane normal points at the peer; offset = (stretched distance / 2 - 1) scaled back: 0.5 - 0.3.
  EXPECT_NEAR(A[0].x(), 1.0, 1e-12);
  EXPECT_NEAR(b[0], 0.2, 1e-12);
  // A vertical neighbour is kept farther away (tall ellipsoid): 1 m above gives 0.5 - 0.9 < 0.
  bvc.build_cell(self, {Eigen::Vector3d(0, 0, 1.0)}, A, b);
  EXPECT_LT(b[0], 0.0);
  EXPECT_FALSE(BufferedVoronoi::inside(Eigen::Vector3d::Zero(), A, b, 1e-9));
}

TEST(sim_bvc, DykstraFindsTheNearestPointOfThePolytope) {
  BufferedVoronoi bvc(crazyflie(), BufferedVoronoi::Options{});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Eigen::Vector3d> peers;
    for (int k = 0; k < 4; ++k) peers.emplace_back(2.0 * U(rng), 2.0 * U(rng), 3.0 * U(rng));
    std::vector<Eigen::Vector3d> A;
    std::vector<double> b;
    bvc.build_cell(Eigen::Vector3d::Zero(), peers, A, b);
    if (!BufferedVoronoi::inside(Eigen::Vector3d::Zero(), A, b, 0.0)) continue;
    const Eigen::Vector3d x(2.0 * U(rng), 2.0 * U(rng), 2.0 * U(rng));
    Eigen::Vector3d y;
    ASSERT_TRUE(bvc.project(x, A, b, y));
    // No feasible sample point is closer to x than the projection.
    const double best = (y - x).norm();
    for (int s = 0; s < 3000; ++s) {
      const Eigen::Vector3d z(0.5 * U(rng), 0.5 * U(rng), 0.5 * U(rng));
      if (BufferedVoronoi::inside(z, A, b, 0.0)) EXPECT_GE((z - x).norm(), best - 1e-3);
    }
  }
}

TEST(sim_im, LookAheadSeesOnlyWhatIsAhead) {
  IntersectionManager im(crazyflie(), IntersectionManager::Options{});
  const Eigen::Vector3d p(0, 0, 1), dir(1, 0, 0);
  EXPECT_TRUE(im.blocks(p, dir, 0.5, Eigen::Vector3d(0.6, 0.1, 1.05)));   // ahead, within the sweep + radius
  EXPECT_FALSE(im.blocks(p, dir, 0.5, Eigen::Vector3d(0.8, 0.0, 1.0)));   // beyond the look-ahead
  EXPECT_FALSE(im.blocks(p, dir, 0.5, Eigen::Vector3d(-0.1, 0.0, 1.0)));  // behind
  EXPECT_FALSE(im.blocks(p, dir, 0.5, Eigen::Vector3d(0.3, 0.25, 1.0)));  // beside, clear
  EXPECT_FALSE(im.blocks(p, dir, 0.5, Eigen::Vector3d(0.3, 0.0, 1.2)));   // above the safety height
}

TEST(sim_baselines, EachReachesItsGoalsInAnEasyScene) {
  const std::vector<Eigen::Vector3d> s{{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  std::vector<Eigen::Vector3d> g;
  for (const auto& p : s) g.push_back(p + Eigen::Vector3d(0.5, 2.0, 0.2));
  for (const char* name : {"im", "bvc", "apf"}) {
    RunResult r = run(name, s, g);
    EXPECT_TRUE(r.reached) << name;
    EXPECT_FALSE(r.deadlock) << name;
    EXPECT_TRUE(r.collisions.empty()) << name;
    EXPECT_GT(r.makespan, 2.0) << name;  // 2.1 m at <= 1 m/s
  }
}

TEST(sim_baselines, HeadOnDeadlocksImAndBvcWithoutSidestep) {
  const std::vector<Eigen::Vector3d> s{{0, 0, 1}, {2, 0, 1}}, g{{2, 0, 1}, {0, 0, 1}};
  RunResult im = run("im", s, g);
  EXPECT_TRUE(im.deadlock);
  EXPECT_FALSE(im.reached);
  EXPECT_TRUE(im.collisions.empty());
  RunResult bvc = run("bvc", s, g, {{"sidestep_threshold", 0.0}});
  EXPECT_TRUE(bvc.deadlock);
  EXPECT_TRUE(bvc.collisions.empty());
  RunResult side = run("bvc", s, g);  // the firmware's side-step rule resolves it
  EXPECT_TRUE(side.reached);
  EXPECT_TRUE(side.collisions.empty());
  RunResult apf = run("apf", s, g, {{"max_speed", 0.3}});  // symmetric: a local minimum
  EXPECT_TRUE(apf.deadlock);
  EXPECT_TRUE(apf.collisions.empty());
}

TEST(sim_baselines, BlindControllersCollideExactlyWherePathsMeet) {
  // Two independent crossings far apart: two collision episodes, pairs (0,1) and (2,3).
  const std::vector<Eigen::Vector3d> s{{0, 0, 1}, {1, -1, 1}, {10, 0, 1}, {11, -1, 1}};
  const std::vector<Eigen::Vector3d> g{{2, 0, 1}, {1, 1, 1}, {12, 0, 1}, {11, 1, 1}};
  const std::map<std::string, std::map<std::string, double>> blind{
      {"im", {{"lookahead_scale", 0.0}}},
      {"apf", {{"k_repulse", 0.0}}},
      {"bvc", {{"ellipsoid_x", 0.01}, {"ellipsoid_y", 0.01}, {"ellipsoid_z", 0.01}}}};
  for (const auto& [name, opts] : blind) {
    RunResult r = run(name, s, g, opts);
    ASSERT_EQ(r.collisions.size(), 2u) << name;
    EXPECT_EQ(r.collisions[0].i, 0) << name;
    EXPECT_EQ(r.collisions[0].j, 1) << name;
    EXPECT_EQ(r.collisions[1].i, 2) << name;
    EXPECT_EQ(r.collisions[1].j, 3) << name;
    EXPECT_TRUE(r.reached) << name;
    RunResult safe = run(name, s, g);  // with avoidance on, the same scene has none
    EXPECT_TRUE(safe.collisions.empty()) << name;
  }
}

TEST(sim_baselines, UnknownNameOrOptionIsRejected) {
  EXPECT_THROW(make_reactive_controller("orca", crazyflie(), {}), std::invalid_argument);
  EXPECT_THROW(make_reactive_controller("im", crazyflie(), {{"speed", 1.0}}), std::invalid_argument);
}
