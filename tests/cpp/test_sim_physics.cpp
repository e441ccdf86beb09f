// Simulator core: downwash model physics, neighbour grid, tracking limits, grid == all pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "windres/sim/downwash_model.hpp"
#include "windres/sim/neighbor_grid.hpp"
#include "windres/sim/reference_follower.hpp"
#include "windres/sim/simulator.hpp"
#include "windres/sim/tracking_controller.hpp"
#include "sim_fixtures.hpp"

using namespace windres;
using namespace windres::sim;

namespace {

using fixtures::crazyflie;

std::vector<SampledTrajectory> hold(const std::vector<Eigen::Vector3d>& pts, int samples, double dt) {
  std::vector<SampledTrajectory> out;
  for (const auto& p : pts) out.emplace_back(0.0, dt, std::vector<Eigen::Vector3d>(samples, p));
  return out;
}

RunResult run_hold(const std::vector<Eigen::Vector3d>& pts, double seconds, SimConfig cfg) {
  const Scenario sc = fixtures::scene(crazyflie(), pts, pts);
  ReferenceFollower f(hold(pts, static_cast<int>(seconds / 0.01) + 1, 0.01));
  cfg.max_time = seconds;
  cfg.stop_when_done = false;
  return simulate(sc, f, cfg);
}

}  // namespace

TEST(sim_downwash, MomentumTheoryHoverVelocity) {
  const DroneParams d = crazyflie();
  DownwashModel m(d, DownwashParams{});
  const double area = std::numbers::pi * d.rotor_radius * d.rotor_radius;
  const double vh = std::sqrt(d.mass * 9.81 / 4.0 / (2.0 * 1.225 * area));
  EXPECT_NEAR(m.hover_induced_velocity(), vh, 1e-9);
  EXPECT_NEAR(vh, 4.3, 0.05);  // Crazyflie 2.1: ~4.3 m/s
  EXPECT_NEAR(m.exit_velocity(), 2.0 * vh, 1e-9);
  EXPECT_NEAR(m.centreline_speed(0.0), vh, 1e-9);  // actuator disk: v_h at the disk
}

TEST(sim_downwash, FarJetConservesThrustMomentum) {
  const DroneParams d = crazyflie();
  DownwashModel m(d, DownwashParams{});
  for (double depth : {0.5, 1.0, 2.0}) {
    // J = rho * integral of u^2 over the cross-section, numerically
    double J = 0.0;
    const double dr = 1e-4;
    for (double r = 0.5 * dr; r < 3.0; r += dr) {
      const double u = m.hover_speed(-depth, r);
      J += 1.225 * u * u * 2.0 * std::numbers::pi * r * dr;
    }
    const double disk_factor = 0.5 * (1.0 + depth / std::hypot(depth, m.core_radius()));
    EXPECT_NEAR(J, d.mass * 9.81 * disk_factor * disk_factor, 1e-3) << "depth " << depth;
  }
}

TEST(sim_downwash, DecaysWithDepthAndRadiusAndIsWeakAbove) {
  DownwashModel m(crazyflie(), DownwashParams{});
  double prev = 1e9;
  for (double s = 0.3; s < 3.0; s += 0.3) {
    EXPECT_LT(m.centreline_speed(s), prev);
    prev = m.centreline_speed(s);
    EXPECT_LT(m.hover_speed(-s, 0.2), m.hover_speed(-s, 0.0));
  }
  EXPECT_LT(m.hover_speed(0.3, 0.0), 0.05 * m.hover_speed(-0.3, 0.0));
  EXPECT_GT(m.half_width(1.0), m.half_width(0.5));
}

TEST(sim_downwash, MovingSourceLeavesItsWakeBehind) {
  DownwashModel m(crazyflie(), DownwashParams{});
  const Eigen::Vector3d src(0, 0, 1), vel(1.0, 0, 0);
  const Eigen::Vector3d behind(-0.05, 0, 0.4), ahead(0.05, 0, 0.4);
  EXPECT_GT(-m.air_velocity(src, vel, behind).z(), -m.air_velocity(src, vel, ahead).z());
  const Eigen::Vector3d hover = m.air_velocity(src, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.4));
  const double expected = m.hover_speed(-0.6, 0.0) - m.params().cutoff_speed;  // taper: speed above the cutoff
  EXPECT_NEAR(-hover.z(), expected, 1e-4 * m.hover_speed(-0.6, 0.0));  // table
}

TEST(sim_downwash, ReachBoxContainsEverythingAboveTheCutoff) {
  DownwashModel m(crazyflie(), DownwashParams{});
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::Vector3d lo, hi;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d v(U(rng), U(rng), 0.5 * U(rng));
    const Eigen::Vector3d d(1.5 * U(rng), 1.5 * U(rng), -1.5 + 2.0 * U(rng));
    m.reach_box(v, lo, hi);
    const double u = -m.air_velocity_exact(Eigen::Vector3d::Zero(), v, d).z();  // speed above the cutoff
    if (u > 0.0) {
      EXPECT_TRUE((d.array() >= lo.array()).all() && (d.array() <= hi.array()).all()) << d.transpose();
      EXPECT_TRUE(m.in_reach(d, v)) << d.transpose();
      bool in_slab = false;  // and inside the slab box of its depth
      for (int k = 0; k < DownwashModel::kSlabs; ++k) {
        Eigen::Vector3d l, h;
        m.slab_box(k, v, l, h);
        if (d.z() > l.z() && d.z() <= h.z()) in_slab = (d.array() >= l.array()).all() && (d.array() <= h.array()).all();
      }
      EXPECT_TRUE(in_slab) << d.transpose();
    }
    // the tabulated field agrees with the exact one (up to the truncation at the cutoff)
    const double ut = -m.air_velocity(Eigen::Vector3d::Zero(), v, d).z();
    EXPECT_NEAR(ut, u, 2e-3 * (u + m.params().cutoff_speed)) << d.transpose();
    // the simulator's vertical component is the same, zero beyond the tabulated depths included
    EXPECT_EQ(m.air_z(Eigen::Vector3d::Zero(), v, d), m.air_velocity(Eigen::Vector3d::Zero(), v, d).z())
        << d.transpose();
  }
}

TEST(sim_grid, FindsEveryDroneInABox) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(-5.0, 5.0);
  std::vector<Eigen::Vector3d> pts(500);
  for (auto& p : pts) p = Eigen::Vector3d(U(rng), U(rng), U(rng));
  ColumnGrid g;
  g.build(pts, 0.4);
  for (int q = 0; q < 100; ++q) {
    const double x = U(rng), y = U(rng), w = 0.1 + std::abs(U(rng)) * 0.3;
    std::vector<char> seen(pts.size(), 0);
    g.for_each_in_box(x - w, x + w, y - w, y + w, [&](int i) { seen[i] = 1; });
    for (size_t i = 0; i < pts.size(); ++i)
      if (std::abs(pts[i].x() - x) <= w && std::abs(pts[i].y() - y) <= w) EXPECT_TRUE(seen[i]);
  }
}

TEST(sim_tracking, CommandsStayWithinLimits) {
  const MotionLimits lim{1.0, 0.5, 1.0, 0.5};
  TrackingGains gains;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (int k = 0; k < 5000; ++k) {
    Command c;
    c.position = Eigen::Vector3d(U(rng), U(rng), U(rng));
    c.velocity = Eigen::Vector3d(U(rng), U(rng), U(rng));
    c.acceleration = Eigen::Vector3d(U(rng), U(rng), U(rng));
    Eigen::Vector3d v = clamp_split(Eigen::Vector3d(U(rng), U(rng), U(rng)), lim.v_horizontal, lim.v_vertical);
    const Eigen::Vector3d a = tracking_acceleration(c, Eigen::Vector3d::Zero(), v, lim, gains, 0.01);
    EXPECT_LE(std::hypot(a.x(), a.y()), lim.a_horizontal + 1e-9);
    EXPECT_LE(std::abs(a.z()), lim.a_vertical + 1e-9);
    const Eigen::Vector3d vn = v + 0.01 * a;
    EXPECT_LE(std::hypot(vn.x(), vn.y()), lim.v_horizontal + 1e-9);
    EXPECT_LE(std::abs(vn.z()), lim.v_vertical + 1e-9);
  }
}

TEST(sim_physics, HoverIsStableWithoutWindAndWithNoise) {
  SimConfig cfg;
  cfg.wind = false;
  const std::vector<Eigen::Vector3d> pts{{0, 0, 1}, {0.01, 0, 0.5}};
  RunResult r = run_hold(pts, 5.0, cfg);
  const size_t F = r.times.size();
  for (size_t f = 0; f < F; ++f)
    for (int i = 0; i < 2; ++i)
      for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(r.positions[(f * 2 + i) * 3 + a], pts[i][a]);
  cfg.noise_std = 0.5;
  cfg.seed = 7;
  r = run_hold(pts, 20.0, cfg);
  double worst = 0.0;
  for (size_t f = 0; f < r.times.size(); ++f) worst = std::max(worst, std::abs(r.positions[(f * 2) * 3 + 2] - 1.0));
  EXPECT_GT(worst, 1e-4);  // noise acts...
  EXPECT_LT(worst, 0.05);  // ...but the hover stays bounded
}

TEST(sim_physics, DroneBelowSinksDroneAboveDoesNot) {
  SimConfig cfg;
  const std::vector<Eigen::Vector3d> pts{{0, 0, 1.0}, {0, 0, 0.7}, {2, 0, 1.0}};
  RunResult r = run_hold(pts, 2.0, cfg);
  double sink_below = 0.0, sink_above = 0.0, move_far = 0.0;
  for (size_t f = 0; f < r.times.size(); ++f) {
    sink_above = std::max(sink_above, 1.0 - r.positions[(f * 3 + 0) * 3 + 2]);
    sink_below = std::max(sink_below, 0.7 - r.positions[(f * 3 + 1) * 3 + 2]);
    move_far = std::max(move_far, std::abs(1.0 - r.positions[(f * 3 + 2) * 3 + 2]));
  }
  EXPECT_GT(sink_below, 0.02);
  EXPECT_LT(sink_above, 1e-3);
  EXPECT_LT(move_far, 1e-9);  // 2 m away: outside every jet
}

TEST(sim_physics, GridAndAllPairsGiveTheSameRun) {
  std::vector<Eigen::Vector3d> a, b;
  fixtures::random_endpoints(60, 4, 3.0, 0.5, 1.0, a, b);
  const std::vector<SampledTrajectory> refs = fixtures::straight_lines(a, b);
  const Scenario sc = fixtures::scene(crazyflie(), a, b);
  SimConfig cfg = fixtures::fixed_length(3.0);
  cfg.neighbors = NeighborMode::Grid;
  ReferenceFollower f1(refs), f2(refs);
  RunResult g = simulate(sc, f1, cfg);
  cfg.neighbors = NeighborMode::AllPairs;
  RunResult p = simulate(sc, f2, cfg);
  fixtures::expect_same_run(g, p, "grid and all pairs");
  double moved = 0.0;  // the wind actually did something in this scene
  SimConfig calm = cfg;
  calm.wind = false;
  ReferenceFollower f3(refs);
  RunResult c = simulate(sc, f3, calm);
  for (size_t k = 0; k < c.positions.size(); ++k) moved = std::max(moved, std::abs(c.positions[k] - g.positions[k]));
  EXPECT_GT(moved, 1e-3);
}

// The grid's candidate lists are reused while the skin lasts. Stacked drones that zig-zag
// (the reference reverses every 0.4 s, so velocities and the trailing wakes swing hard) must get
// exactly the all-pairs run, and the lists must be rebuilt as they swing but not every step.
TEST(sim_physics, ReusedNeighbourListsMissNothing) {
  const int n = 48;
  std::vector<SampledTrajectory> refs;
  std::vector<Eigen::Vector3d> starts, goals;
  for (int i = 0; i < n; ++i) {
    // a row of six columns 0.5 m apart, eight drones per column 0.35 m apart: everybody sits in
    // the jets above, and the far wakes (trailing up to seconds behind) swing into the next columns
    const Eigen::Vector3d base(0.5 * (i / 8), 0.0, 0.6 + 0.35 * (i % 8));
    const Eigen::Vector3d swing = (i % 2 ? 1.0 : -1.0) * Eigen::Vector3d(0.38, 0.1, 0.0);
    std::vector<Eigen::Vector3d> s(301);
    for (int k = 0; k < 301; ++k) {
      const double phase = std::fmod(k * 0.01, 0.8) / 0.4;  // 0..2
      s[k] = base + swing * (phase < 1.0 ? phase : 2.0 - phase);
    }
    refs.emplace_back(0.0, 0.01, s);
    starts.push_back(s.front());
    goals.push_back(s.back());
  }
  Scenario sc = fixtures::scene(crazyflie(), starts, goals);
  sc.drone.wind_shape = VerticalSolid::cylinder(0.12, 0.9);  // grows with speed: its box swings too
  sc.drone.wind_growth_per_speed = 0.8;
  SimConfig cfg = fixtures::fixed_length(3.0);
  cfg.neighbors = NeighborMode::Grid;
  ReferenceFollower f1(refs), f2(refs);
  const RunResult g = simulate(sc, f1, cfg);
  double in_wind = 0.0;
  for (double w : g.wind_time) in_wind += w;
  EXPECT_GT(in_wind, 1.0);
  cfg.neighbors = NeighborMode::AllPairs;
  const RunResult p = simulate(sc, f2, cfg);
  fixtures::expect_same_run(g, p, "skin 0.1 m");
  EXPECT_GT(g.neighbor_builds, 10);
  EXPECT_LT(g.neighbor_builds, g.steps + 1);
  EXPECT_EQ(p.neighbor_builds, 0);
  // A wide skin: rebuilds come from the swinging wakes, not from the distance flown.
  cfg.neighbors = NeighborMode::Grid;
  cfg.neighbor_skin = 1.0;
  ReferenceFollower f4(refs);
  const RunResult wide = simulate(sc, f4, cfg);
  fixtures::expect_same_run(wide, p, "skin 1 m");
  EXPECT_LT(wide.neighbor_builds, g.neighbor_builds);
  cfg.neighbor_skin = 0.1;

  // Hovering in each other's jets: the lists last for many steps (the drones only sink a little).
  cfg.neighbors = NeighborMode::Grid;
  ReferenceFollower f3(hold(starts, 1, 0.01));
  const RunResult h = simulate(sc, f3, cfg);
  EXPECT_LT(h.neighbor_builds, h.steps / 4);
}

// Scripted sources that shake on the spot (1 cm, at 0.5 m/s): their wakes swing a metre from side
// to side while nobody moves, so only the velocity part of the skin rule keeps the lists complete.
TEST(sim_physics, SwingingWakesRebuildTheLists) {
  std::vector<Eigen::Vector3d> starts;
  std::vector<SampledTrajectory> scripted;
  for (int k = 0; k < 3; ++k) {
    std::vector<Eigen::Vector3d> s(301);
    for (int t = 0; t < 301; ++t) s[t] = Eigen::Vector3d(1.0 * k + (t / 2 % 2 ? 0.01 : 0.0), 0.0, 3.2);
    starts.push_back(s.front());
    scripted.emplace_back(0.0, 0.01, s);
  }
  for (double x = -1.0; x <= 3.01; x += 0.25)
    for (double z = 0.8; z <= 2.01; z += 0.4) {
      starts.emplace_back(x, 0.0, z);
      scripted.emplace_back();
    }
  Scenario sc = fixtures::scene(crazyflie(), starts, starts);
  sc.scripted = scripted;
  SimConfig cfg = fixtures::fixed_length(3.0);
  cfg.neighbors = NeighborMode::AllPairs;
  ReferenceFollower f1(hold(starts, 1, 0.01)), f2(hold(starts, 1, 0.01));
  const RunResult p = simulate(sc, f1, cfg);
  cfg.neighbors = NeighborMode::Grid;
  const RunResult g = simulate(sc, f2, cfg);
  fixtures::expect_same_run(g, p, "shaking sources");
  EXPECT_GT(g.neighbor_builds, 50);  // the swings, not the (tiny) motion, trigger the rebuilds
}

TEST(sim_physics, BadInputNamesTheDrone) {
  Scenario sc;
  sc.drone = crazyflie();
  sc.starts = {{0, 0, 1}, {0, 0, NAN}};
  sc.goals = {{0, 0, 1}, {0, 0, 1}};
  ReferenceFollower f(hold({{0, 0, 1}, {0, 0, 1}}, 3, 0.01));
  try {
    simulate(sc, f, SimConfig{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("drone 1"), std::string::npos);
  }
}
