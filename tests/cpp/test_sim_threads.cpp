// Threads in the simulator: the core's worker team, and runs that do not depend on the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>

#include "windres/parallel.hpp"
#include "windres/sim/controllers.hpp"
#include "windres/sim/neighbor_grid.hpp"
#include "windres/sim/reference_follower.hpp"
#include "windres/sim/simulator.hpp"
#include "sim_fixtures.hpp"

using namespace windres;
using namespace windres::sim;

namespace {

DroneParams crazyflie() {
  DroneParams d = fixtures::crazyflie();
  d.wind_shape = VerticalSolid::cylinder(0.15, 0.6);  // the wind-buffer metric is exercised too
  d.wind_growth_per_speed = 0.5;
  return d;
}

}  // namespace

TEST(worker_team, EveryMemberRunsOncePerJob) {
  for (int size : {1, 2, 3}) {
    WorkerTeam team(size);
    ASSERT_EQ(team.size(), size);
    std::vector<long> counts(size, 0);
    std::atomic<long> total{0};
    auto job = [&](int m) {
      ++counts[m];  // each member writes only its own entry
      total.fetch_add(m + 1, std::memory_order_relaxed);
    };
    const int runs = size <= 2 ? 20000 : 2000;  // 3 members on a 2-core machine wait for the core
    for (int r = 0; r < runs; ++r) team.run(job);
    for (int m = 0; m < size; ++m) EXPECT_EQ(counts[m], runs) << "member " << m;
    EXPECT_EQ(total.load(), static_cast<long>(runs) * size * (size + 1) / 2);
  }
}

TEST(worker_team, WorkersThatSleptWakeUpForTheNextJob) {
  WorkerTeam team(2);
  std::vector<int> seen(2, 0);
  auto job = [&](int m) { ++seen[m]; };
  team.run(job);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // long past the spinning: asleep
  team.run(job);
  EXPECT_EQ(seen[0], 2);
  EXPECT_EQ(seen[1], 2);
}

TEST(worker_team, AMembersExceptionReachesTheCaller) {
  WorkerTeam team(2);
  auto job = [](int m) {
    if (m == 1) throw std::runtime_error("member one failed");
  };
  try {
    team.run(job);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "member one failed");
  }
  int calls = 0;
  auto fine = [&](int m) {
    if (m == 0) ++calls;
  };
  team.run(fine);  // the team still works
  EXPECT_EQ(calls, 1);
}

// The simulator's parts go to the same member every step; every task runs once.
TEST(worker_team, DealsEachTaskToOneMember) {
  for (int size : {1, 2, 3}) {
    WorkerTeam team(size);
    std::vector<int> runs(10, 0), member(10, -1);
    std::vector<std::thread::id> ids(size);
    auto name_members = [&](int m) { ids[m] = std::this_thread::get_id(); };
    team.run(name_members);
    team.for_each_dealt(10, [&](int k) {
      ++runs[k];
      for (int m = 0; m < size; ++m)
        if (ids[m] == std::this_thread::get_id()) member[k] = m;
    });
    for (int k = 0; k < 10; ++k) {
      EXPECT_EQ(runs[k], 1) << "task " << k;
      EXPECT_EQ(member[k], k % size) << "task " << k;
    }
  }
}

// Members that meet after each round see every other member's writes of that round (each reads
// the whole array its team wrote the round before), in one job of many rounds and in the next job.
TEST(worker_team, MeetingsOrderTheRoundsOfAJob) {
  for (int size : {1, 2, 3}) {
    WorkerTeam team(size);
    const int rounds = size <= 2 ? 20000 : 500;
    std::vector<long> value[2] = {std::vector<long>(size, 0), std::vector<long>(size, 0)};
    std::vector<long> wrong(size, 0);
    auto job = [&](int m) {
      for (int r = 1; r <= rounds; ++r) {
        value[r & 1][m] = r;  // this round's entry; the last round's are read
        long sum = 0;
        for (long v : value[(r - 1) & 1]) sum += v;
        if (sum != static_cast<long>(size) * (r - 1)) ++wrong[m];
        if (!team.meet(m)) return;
      }
    };
    for (int job_runs = 0; job_runs < 2; ++job_runs) {
      for (auto& v : value) std::fill(v.begin(), v.end(), 0);
      team.run(job);
      for (int m = 0; m < size; ++m) {
        EXPECT_EQ(wrong[m], 0) << size << " members, member " << m;
        EXPECT_EQ(value[rounds & 1][m], rounds) << size << " members, member " << m;
      }
    }
  }
}

// A member that throws in a job of meetings lets the others leave theirs; the error reaches the
// caller, and the team meets normally in the next job.
TEST(worker_team, AFailedMemberReleasesTheMeetings) {
  WorkerTeam team(3);
  std::vector<int> left(3, 0);
  auto job = [&](int m) {
    for (int r = 0; r < 100; ++r) {
      if (m == 2 && r == 10) throw std::runtime_error("member two failed");
      if (!team.meet(m)) {
        left[m] = r;
        return;
      }
    }
  };
  try {
    team.run(job);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "member two failed");
  }
  for (int m : {0, 1}) {  // at the meeting member two never came to (or as they left the one before)
    EXPECT_GE(left[m], 9) << "member " << m;
    EXPECT_LE(left[m], 10) << "member " << m;
  }
  std::vector<int> met(3, 0);
  auto fine = [&](int m) {
    for (int r = 0; r < 50; ++r) met[m] += team.meet(m);
  };
  team.run(fine);
  for (int m = 0; m < 3; ++m) EXPECT_EQ(met[m], 50) << "member " << m;
}

// parallel_for (the footprints, the exact check) runs every index once and reports a failure:
// on one thread at once, on several after the other indices ran.
TEST(worker_team, ParallelForRunsEveryIndexAndRethrows) {
  for (int threads : {0, 1, 2, 3}) {
    std::vector<std::atomic<int>> seen(100);
    parallel_for(seen.size(), threads, [&](std::size_t i) { ++seen[i]; });
    for (const auto& s : seen) EXPECT_EQ(s.load(), 1) << threads << " threads";
    std::atomic<int> ran{0};
    EXPECT_THROW(parallel_for(50, threads,
                              [&](std::size_t i) {
                                ++ran;
                                if (i == 7) throw std::runtime_error("index 7");
                              }),
                 std::runtime_error);
    const bool several = threads > 1 || (threads == 0 && hardware_threads() > 1);
    EXPECT_EQ(ran.load(), several ? 50 : 8) << threads << " threads";
  }
}

TEST(sim_threads, ChoosesThreadsForTheSwarm) {
  EXPECT_EQ(threads_for(0, 10), 1);  // automatic: a small swarm's step is too short to share
  EXPECT_EQ(threads_for(0, kShareStepsFrom - 1), 1);
  EXPECT_GE(threads_for(0, 500), 1);
  EXPECT_LE(threads_for(0, 500), 8);
  EXPECT_EQ(threads_for(3, 500), 3);
  EXPECT_EQ(threads_for(4, 2), 2);  // never more members than drones
  EXPECT_THROW(threads_for(-1, 10), std::invalid_argument);
  SimConfig cfg;
  cfg.threads = -2;
  try {
    cfg.check();
    FAIL() << "accepted threads = -2";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("threads"), std::string::npos) << e.what();
  }
}

// The members' cell ranges cut the drones and the close pairs into disjoint parts that together
// give the whole.
TEST(sim_threads, GridSplitPartitionsDronesAndPairs) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 4.0);
  std::vector<Eigen::Vector3d> pts(300);
  for (auto& p : pts) p = Eigen::Vector3d(U(rng), U(rng), U(rng) / 2.0);
  ColumnGrid g;
  g.build(pts, 0.5);
  for (int parts : {1, 2, 3, 7}) {
    std::vector<int> bounds;
    g.split(parts, bounds);
    ASSERT_EQ(bounds.size(), static_cast<size_t>(parts + 1));
    EXPECT_EQ(bounds.front(), 0);
    EXPECT_EQ(bounds.back(), g.cells());
    std::vector<int> owner(pts.size(), -1);
    for (int m = 0; m < parts; ++m) {
      ASSERT_LE(bounds[m], bounds[m + 1]);
      const int share = g.begin(bounds[m + 1]) - g.begin(bounds[m]);
      EXPECT_LE(std::abs(share - static_cast<int>(pts.size()) / parts), 40) << parts << " parts, member " << m;
      for (int k = g.begin(bounds[m]); k < g.begin(bounds[m + 1]); ++k) {
        ASSERT_EQ(owner[g.items()[k]], -1);
        owner[g.items()[k]] = m;
      }
    }
    for (int o : owner) ASSERT_GE(o, 0);
    std::vector<std::pair<int, int>> whole, parts_seen;
    g.for_each_close_pair(0.4, 0, g.cells(), [&](int i, int j) { whole.emplace_back(i, j); });
    for (int m = 0; m < parts; ++m)
      g.for_each_close_pair(0.4, bounds[m], bounds[m + 1], [&](int i, int j) { parts_seen.emplace_back(i, j); });
    std::sort(whole.begin(), whole.end());
    std::sort(parts_seen.begin(), parts_seen.end());
    EXPECT_EQ(whole, parts_seen);
    size_t expected = 0;  // and the whole is every pair within 0.4 per coordinate
    for (size_t i = 0; i < pts.size(); ++i)
      for (size_t j = i + 1; j < pts.size(); ++j) expected += ((pts[i] - pts[j]).cwiseAbs().maxCoeff() <= 0.4);
    EXPECT_EQ(whole.size(), expected);
  }
}

// A swarm crossing a 3 m box (wind, noise, disturbance rejection, two scripted drones, and a
// head-on pair that collides): identical for every thread count in both neighbour modes.
TEST(sim_threads, RunDoesNotDependOnTheThreadCount) {
  const int n = 90;
  std::vector<Eigen::Vector3d> a, b;
  fixtures::random_endpoints(n, 11, 3.0, 0.5, 1.5, a, b);
  a[0] = {0.0, 5.0, 1.0};  // 0 and 1 meet head-on at (1, 5, 1)
  b[0] = {2.0, 5.0, 1.0};
  a[1] = {2.0, 5.0, 1.0};
  b[1] = {0.0, 5.0, 1.0};
  const std::vector<SampledTrajectory> refs = fixtures::straight_lines(a, b);
  Scenario sc = fixtures::scene(crazyflie(), a, b);
  sc.scripted.resize(n);
  sc.scripted[5] = refs[5];
  sc.scripted[17] = refs[17];
  SimConfig cfg = fixtures::fixed_length(3.0);
  cfg.noise_std = 0.2;
  cfg.seed = 3;
  for (NeighborMode mode : {NeighborMode::Grid, NeighborMode::AllPairs}) {
    cfg.neighbors = mode;
    cfg.threads = 1;
    ReferenceFollower f1(refs);
    const RunResult one = simulate(sc, f1, cfg);
    ASSERT_FALSE(one.collisions.empty());  // the scene does exercise the collision bookkeeping
    double in_wind = 0.0;
    for (double w : one.wind_time) in_wind += w;
    ASSERT_GT(in_wind, 0.0);
    for (int threads : {2, 3, 4, 5}) {
      cfg.threads = threads;
      ReferenceFollower f(refs);
      fixtures::expect_same_run(
          one, simulate(sc, f, cfg),
          std::string(mode == NeighborMode::Grid ? "grid" : "all pairs") + ", " + std::to_string(threads) + " threads");
    }
  }
}

// Reactive controllers command the whole swarm on the calling thread; the rest is shared.
TEST(sim_threads, ReactiveRunsDoNotDependOnTheThreadCount) {
  std::vector<Eigen::Vector3d> s, g;
  for (int k = 0; k < 6; ++k) {
    s.emplace_back(0.0, 0.5 * k, 1.0);
    g.emplace_back(2.0, 0.5 * (5 - k), 1.0);
  }
  Scenario sc;
  sc.drone = crazyflie();
  sc.starts = s;
  sc.goals = g;
  SimConfig cfg;
  cfg.max_time = 30.0;
  for (const std::string name : {"apf", "im"}) {
    cfg.threads = 1;
    auto c1 = make_reactive_controller(name, sc.drone, {});
    const RunResult one = simulate(sc, *c1, cfg);
    cfg.threads = 3;
    auto c3 = make_reactive_controller(name, sc.drone, {});
    fixtures::expect_same_run(one, simulate(sc, *c3, cfg), name);
  }
}

namespace {

// Holds every drone at its start until `when`, then fails: in command() (on the calling thread),
// or, as an independent tracker, in command_one on the team's other threads only.
class FailingController final : public Controller {
 public:
  FailingController(std::vector<Eigen::Vector3d> hold, double when, bool independent)
      : hold_(std::move(hold)), when_(when), independent_(independent), caller_(std::this_thread::get_id()) {}
  std::string name() const override { return "failing"; }
  void command(const WorldState& world, std::vector<Command>& out) override {
    if (!independent_ && world.t >= when_) throw std::runtime_error("controller failed on the calling thread");
    for (size_t i = 0; i < out.size(); ++i) command_one(0.0, static_cast<int>(i), out[i]);
  }
  bool independent() const override { return independent_; }
  void command_one(double t, int drone, Command& out) const override {
    if (t >= when_ && std::this_thread::get_id() != caller_)
      throw std::runtime_error("tracker failed on a team thread");
    out = Command{};
    out.position = hold_[drone];
  }
  bool done(double) const override { return false; }

 private:
  std::vector<Eigen::Vector3d> hold_;
  double when_;
  bool independent_;
  std::thread::id caller_;
};

// 40 drones held at random starts for 2 s.
struct HeldScene {
  std::vector<Eigen::Vector3d> starts;
  Scenario scenario;
  SimConfig config = fixtures::fixed_length(2.0);
  HeldScene() {
    std::vector<Eigen::Vector3d> goals;
    fixtures::random_endpoints(40, 5, 3.0, 0.5, 1.5, starts, goals);
    scenario = fixtures::scene(crazyflie(), starts, starts);
  }
};

// Expects the run to end with a runtime_error that says `expected`.
void expect_run_error(const Scenario& sc, Controller& c, const SimConfig& cfg, const std::string& expected) {
  try {
    simulate(sc, c, cfg);
    ADD_FAILURE() << "no error with " << cfg.threads << " threads";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), expected) << cfg.threads << " threads";
  }
}

}  // namespace

// A failure on any thread of the team ends the run with its error (the others stop waiting for
// the failed member), on the calling thread.
TEST(sim_threads, AFailingMemberEndsTheRunWithItsError) {
  HeldScene held;
  const Scenario& sc = held.scenario;
  SimConfig& cfg = held.config;
  const std::vector<Eigen::Vector3d>& a = held.starts;
  for (bool independent : {false, true})
    for (int threads : {2, 3}) {
      cfg.threads = threads;
      FailingController c(a, 0.5, independent);
      expect_run_error(sc, c, cfg,
                       independent ? "tracker failed on a team thread" : "controller failed on the calling thread");
      // and the same team size runs normally afterwards
      FailingController fine(a, 1e9, independent);
      EXPECT_EQ(simulate(sc, fine, cfg).steps, 200) << threads << " threads";
    }
}

namespace {

// Holds every drone at its start, and from `when` on commands a non-finite acceleration to the
// drones in `broken`.
class DivergingController final : public Controller {
 public:
  DivergingController(std::vector<Eigen::Vector3d> hold, double when, std::vector<int> broken)
      : hold_(std::move(hold)), when_(when), broken_(std::move(broken)) {}
  std::string name() const override { return "diverging"; }
  void command(const WorldState& world, std::vector<Command>& out) override {
    for (size_t i = 0; i < out.size(); ++i) command_one(world.t, static_cast<int>(i), out[i]);
  }
  bool independent() const override { return true; }
  void command_one(double t, int drone, Command& out) const override {
    out = Command{};
    out.position = hold_[drone];
    if (t >= when_ && std::find(broken_.begin(), broken_.end(), drone) != broken_.end())
      out.acceleration.z() = std::numeric_limits<double>::quiet_NaN();
  }
  bool done(double) const override { return false; }

 private:
  std::vector<Eigen::Vector3d> hold_;
  double when_;
  std::vector<int> broken_;
};

}  // namespace

// A drone whose state stops being finite ends the run with an error naming the first such drone
// and the time, whichever member integrated it (with self-paced members, and with noise, where the
// calling thread gives the orders).
TEST(sim_threads, ADivergingDroneEndsTheRunWithTheSameErrorForEveryTeam) {
  HeldScene held;
  SimConfig& cfg = held.config;
  for (double noise : {0.0, 0.01})
    for (NeighborMode mode : {NeighborMode::Grid, NeighborMode::AllPairs})
      for (int threads : {1, 2, 3}) {
        cfg.noise_std = noise;
        cfg.neighbors = mode;
        cfg.threads = threads;
        DivergingController c(held.starts, 0.495, {12, 7, 25});  // commanded at t = 0.5: diverged at 0.51
        expect_run_error(held.scenario, c, cfg, "simulation diverged: drone 7 at t = 0.510000");
      }
}

// A run whose time-out would need absurd frame buffers starts with a few frames and doubles them as
// it goes (between steps, while no part records): the frames match a run sized for all its frames.
TEST(sim_threads, FrameBuffersGrowWithTheRun) {
  std::vector<Eigen::Vector3d> at;
  for (int i = 0; i < 4096; ++i) at.emplace_back(0.4 * (i % 64), 0.4 * (i / 64), 1.0);  // within the pair radius
  const Scenario sc = fixtures::scene(crazyflie(), at, at);
  auto run = [&](double max_time, int threads) {
    ReferenceFollower hold(fixtures::straight_lines(at, at, 2));
    SimConfig cfg;
    cfg.dt = 0.1;
    cfg.max_time = max_time;  // 4000 s of frames for 4096 drones: sized for 64, then doubled
    cfg.settle_time = 8.0;    // at the goals from the start: stops after 80 steps
    cfg.threads = threads;
    return simulate(sc, hold, cfg);
  };
  const RunResult sized = run(20.0, 1);
  ASSERT_GT(sized.times.size(), 64u);
  for (int threads : {1, 2}) {
    const RunResult grown = run(4000.0, threads);
    ASSERT_EQ(grown.times.size(), sized.times.size());
    for (size_t k = 0; k < sized.times.size(); ++k) EXPECT_EQ(grown.times[k], sized.times[k]);
    EXPECT_EQ(grown.positions.size(), sized.times.size() * 3 * at.size());
    fixtures::expect_same_run(grown, sized, "grown buffers, " + std::to_string(threads) + " threads");
  }
}
