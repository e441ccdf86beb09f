// Detours: waypoint paths, per-pair compatibility, chained legs, clearance, path search and the
// sequential construction that makes every schedule exist.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "windres/grid/continuous_validation.hpp"
#include "windres/schedule/pairwise_delays.hpp"
#include "windres/schedule/formation.hpp"
#include "windres/schedule/sequential_legs.hpp"

using namespace windres;

namespace {

const Box kRoom{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(5, 5, 3)};

Formation::Points rows(const std::vector<Eigen::Vector3d>& pts) {
  Formation::Points m(pts.size(), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) m.row(i) = pts[i].transpose();
  return m;
}

// Legs of a construction as a formation with paths and chains, scheduled like straight lines,
// then joined into one flight per drone (holding at each leg's end until the next leaves).
struct LegPlan {
  Formation formation;  // one entry per drone
  std::vector<double> start_times;
};

LegPlan join(const DroneProfile& profile, const SequentialLegs& seq, const Formation& legs, const Schedule& s,
             const std::vector<Eigen::Vector3d>& starts, const std::vector<Eigen::Vector3d>& goals) {
  Formation f(profile, rows(starts), rows(goals), GridSpec(0.1, 0.1), 1);
  std::vector<double> start_times(starts.size(), 0.0);
  for (int d = 0; d < static_cast<int>(starts.size()); ++d) {
    std::vector<Eigen::Vector3d> w{starts[d]};
    std::vector<double> holds{0.0};
    double end = -1.0;
    for (std::size_t k = 0; k < seq.legs.size(); ++k) {
      if (seq.legs[k].drone != d) continue;
      const double leave = s.start_steps[k] * 0.1;
      if (end < 0) start_times[d] = leave;
      else holds.back() = leave - end;
      end = leave + legs.durations()[k];
      for (std::size_t i = 1; i < seq.legs[k].waypoints.size(); ++i)
        w.push_back(seq.legs[k].waypoints[i]), holds.push_back(0.0);
    }
    if (w.size() > 2) f.set_path(d, WaypointPath(w, profile.limits(), holds), f.check_interval(0.02));
  }
  return {std::move(f), start_times};
}

LegPlan schedule_legs(const DroneProfile& profile, const SequentialLegs& seq, const PairModes& modes,
                      const std::vector<Eigen::Vector3d>& starts, const std::vector<Eigen::Vector3d>& goals) {
  std::vector<Eigen::Vector3d> from, to;
  for (const Leg& l : seq.legs) from.push_back(l.waypoints.front()), to.push_back(l.waypoints.back());
  Formation f(profile, rows(from), rows(to), GridSpec(0.1, 0.1), 1);
  const double h = f.check_interval(0.02);
  std::vector<int> last(64, -1);
  for (std::size_t k = 0; k < seq.legs.size(); ++k) {
    if (seq.legs[k].waypoints.size() > 2)
      f.set_path(static_cast<int>(k), WaypointPath(seq.legs[k].waypoints, profile.limits()), h);
    int& prev = last.at(seq.legs[k].drone);
    if (prev >= 0) f.chain(prev, static_cast<int>(k));
    prev = static_cast<int>(k);
  }
  ScheduleOptions opt;
  std::vector<std::pair<int, int>> relaxed;
  for (const auto& [i, j] : modes.relaxed())
    for (std::size_t a = 0; a < seq.legs.size(); ++a)
      for (std::size_t b = 0; b < seq.legs.size(); ++b)
        if (seq.legs[a].drone == i && seq.legs[b].drone == j) relaxed.emplace_back(a, b);
  const PairModes leg_modes(modes.base(), relaxed);
  return join(profile, seq, f, f.schedule(leg_modes, opt), starts, goals);
}

}  // namespace

TEST(WaypointPath, RestsAtEveryWaypointAndHolds) {
  const DroneProfile profile = fixtures::test_profile();
  const std::vector<Eigen::Vector3d> w{{0, 0, 1}, {1, 0, 1}, {1, 1, 1.5}};
  const WaypointPath path(w, profile.limits(), {0.0, 0.7, 0.0});
  const double t1 = path.segments()[0].duration();
  EXPECT_NEAR(path.duration(), t1 + 0.7 + path.segments()[1].duration(), 1e-12);
  EXPECT_TRUE(path.position(t1 + 0.35).isApprox(w[1], 1e-12));  // holding
  const PolynomialTrajectory poly = path.to_polynomial();
  // Each segment's own pieces (accelerate, cruise if any, decelerate), and one for the hold.
  EXPECT_EQ(poly.pieces().size(), path.segments()[0].to_polynomial().pieces().size() + 1 +
                                      path.segments()[1].to_polynomial().pieces().size());
  for (double t = 0.0; t <= path.duration(); t += 0.01) {
    ASSERT_LT((poly.position(t) - path.position(t)).norm(), 1e-9) << "t = " << t;
  }
  EXPECT_LT(poly.velocity(t1).norm(), 1e-9);
  const auto samples = path.samples(0.02);
  EXPECT_TRUE(samples.back().isApprox(w.back(), 1e-12));
  EXPECT_THROW(WaypointPath({w[0]}, profile.limits()), std::invalid_argument);
  EXPECT_THROW(WaypointPath(w, profile.limits(), {0.0, -1.0, 0.0}), std::invalid_argument);
}

TEST(PairModes, RelaxedPairsUsePartialDelays) {
  const DroneProfile profile = fixtures::test_profile();
  // Drone 1 flies under drone 0's hover spot: in full mode it must wait for 0 to leave.
  const Formation f(profile, rows({{1, 1, 1.6}, {0, 1, 1.2}}), rows({{3, 3, 1.6}, {2, 1, 1.2}}), GridSpec(0.1, 0.1), 1);
  const DelayMatrix full = f.delays(Compatibility::Full, 0.02);
  const DelayMatrix partial = f.delays(Compatibility::Partial, 0.02);
  const DelayMatrix relaxed = f.delays(PairModes(Compatibility::Full, {{0, 1}}), 0.02);
  ASSERT_TRUE(full.constrained(0, 1));
  EXPECT_FALSE(partial.constrained(0, 1));
  EXPECT_EQ(relaxed.at(0, 1), partial.at(0, 1));
  EXPECT_EQ(relaxed.at(1, 0), partial.at(1, 0));
}

TEST(Formation, ChainedLegsLeaveAfterArrivalAndNeverBefore) {
  const DroneProfile profile = fixtures::test_profile();
  // One drone in two legs via a parking spot, and a second drone that crosses nowhere near.
  Formation f(profile, rows({{1, 1, 1}, {1, 2, 1}, {4, 4, 1}}), rows({{1, 2, 1}, {3, 2, 1}, {4, 3, 1}}),
              GridSpec(0.1, 0.1), 1);
  f.chain(0, 1);
  EXPECT_THROW(f.chain(0, 2), std::invalid_argument);  // leg 2 does not start where leg 0 ends
  const DelayMatrix d = f.delays(Compatibility::Full, 0.02);
  EXPECT_FALSE(d.exists(1, 0));
  EXPECT_EQ(d.at(0, 1), static_cast<std::int64_t>(std::ceil(f.durations()[0] / 0.1 - 1e-9)));
  const Schedule s = f.schedule(Compatibility::Full, ScheduleOptions{});
  EXPECT_GE(s.start_steps[1] * 0.1, s.start_steps[0] * 0.1 + f.durations()[0] - 1e-9);
}

TEST(StaticClearance, AgreesWithThePairCheckAndTheFlightLine) {
  const DroneProfile profile = fixtures::test_profile();
  const StaticClearance c(profile, 0.05, 0.1);
  const Eigen::Vector3d a(0, 1, 1), b(3, 1, 1);
  EXPECT_TRUE(
      c.flight_clash(StraightLineMotion(a, b, profile.limits()), Eigen::Vector3d(1.5, 1.1, 1), Compatibility::Partial));
  EXPECT_FALSE(
      c.flight_clash(StraightLineMotion(a, b, profile.limits()), Eigen::Vector3d(1.5, 1.5, 1), Compatibility::Full));
  // Under the line in its wind: a clash in full mode only.
  const Eigen::Vector3d below(1.5, 1.0, 0.6);
  EXPECT_TRUE(c.flight_clash(StraightLineMotion(a, b, profile.limits()), below, Compatibility::Full));
  EXPECT_FALSE(c.flight_clash(StraightLineMotion(a, b, profile.limits()), below, Compatibility::Partial));
  EXPECT_TRUE(c.hover_clash(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 1.5), Compatibility::Full));
  EXPECT_FALSE(c.hover_clash(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 1.5), Compatibility::Partial));
}

TEST(StaticClearance, AnUpperDroneCloseBesideALowerOneCanNeitherArriveNorLeave) {
  const DroneProfile profile = fixtures::test_profile();
  const StaticClearance c(profile, 0.02, 0.1);
  const Eigen::Vector3d low(2, 2, 1);
  // The nearest pose 0.3 m up that is clear of the lower drone at rest: the upper drone's wind
  // grows as soon as it moves, so it can neither arrive there nor leave while the lower one hovers;
  // the lower one can. A little farther out, both can.
  const double dz = 0.3;
  double gap = 0.0;
  while (c.hover_clash(low, low + Eigen::Vector3d(gap, 0, dz), Compatibility::Full)) gap += 0.002;
  const Eigen::Vector3d up = low + Eigen::Vector3d(gap, 0, dz), far = low + Eigen::Vector3d(gap + 0.15, 0, dz);
  EXPECT_FALSE(c.arrival_clear(up, low, Compatibility::Full));
  EXPECT_FALSE(c.departure_clear(up, low, Compatibility::Full));
  EXPECT_TRUE(c.arrival_clear(low, up, Compatibility::Full));
  EXPECT_TRUE(c.departure_clear(low, up, Compatibility::Full));
  EXPECT_TRUE(c.arrival_clear(far, low, Compatibility::Full));
  EXPECT_TRUE(c.departure_clear(far, low, Compatibility::Full));
  // Partial compatibility only keeps the safety buffers apart: the upper drone's wind does not count.
  EXPECT_TRUE(c.arrival_clear(up, low, Compatibility::Partial));
  EXPECT_GT(c.approach_reach_xy(), gap);
}

TEST(SequentialLegs, TheDroneThatCannotArriveSecondArrivesFirst) {
  const DroneProfile profile = fixtures::test_profile();
  const StaticClearance c(profile, 0.02, 0.1);
  // An upper goal beside a lower one, as close as the lower drone can still arrive under it while
  // the upper drone cannot arrive above it (its wind grows as it moves).
  const Eigen::Vector3d low(2.5, 2.5, 1.0);
  std::optional<Eigen::Vector3d> up;
  for (double dx = 0.0; dx < 0.6 && !up; dx += 0.005) {
    const Eigen::Vector3d q = low + Eigen::Vector3d(dx, 0, 0.5);
    if (!c.hover_clash(low, q, Compatibility::Full) && c.arrival_clear(low, q, Compatibility::Full) &&
        !c.arrival_clear(q, low, Compatibility::Full))
      up = q;
  }
  ASSERT_TRUE(up.has_value());
  // Drone 0 (the lower goal) comes first in index order and has the shorter flight.
  const std::vector<Eigen::Vector3d> starts{{2.5, 1.5, 1.0}, {*up + Eigen::Vector3d(0, 2.0, 0.5)}};
  const std::vector<Eigen::Vector3d> goals{low, *up};
  const SequentialLegs seq = sequential_legs(c, starts, goals, Compatibility::Full, kRoom);
  std::vector<std::size_t> arrival(2);
  for (std::size_t k = 0; k < seq.legs.size(); ++k)
    if ((seq.legs[k].waypoints.back() - goals[seq.legs[k].drone]).norm() < 1e-12) arrival[seq.legs[k].drone] = k;
  EXPECT_LT(arrival[1], arrival[0]);
  const LegPlan plan = schedule_legs(profile, seq, Compatibility::Full, starts, goals);
  EXPECT_TRUE(plan.formation.validate(plan.start_times, Compatibility::Full, 0.02).valid);
}

TEST(PathSearch, GoesAroundAParkedDroneAndStaysInTheRoom) {
  const DroneProfile profile = fixtures::test_profile();
  const StaticClearance c(profile, 0.05, 0.1);
  const Eigen::Vector3d a(1, 2, 1.5), b(4, 2, 1.5);
  const std::vector<Hover> parked{{Eigen::Vector3d(2.5, 2, 1.5), Compatibility::Full}};
  const auto path = find_path(c, a, b, parked, kRoom, PathSearchOptions{});
  ASSERT_TRUE(path.has_value());
  EXPECT_GT(path->size(), 2u);
  for (std::size_t k = 0; k + 1 < path->size(); ++k) EXPECT_TRUE(c.flight_clear((*path)[k], (*path)[k + 1], parked));
  for (const auto& w : *path) EXPECT_TRUE(kRoom.contains(w));
  // A wall of drones across a narrow room leaves only the lattice search, then nothing.
  std::vector<Hover> wall;
  for (double y = 0.0; y <= 1.0001; y += 0.2)
    for (double z = 0.0; z <= 1.0001; z += 0.3) wall.push_back({Eigen::Vector3d(2.5, y, z), Compatibility::Full});
  const Box narrow{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(5, 1, 1)};
  EXPECT_FALSE(
      find_path(c, Eigen::Vector3d(1, 0.5, 0.5), Eigen::Vector3d(4, 0.5, 0.5), wall, narrow, PathSearchOptions{}));
}

TEST(SequentialLegs, HeadOnSwapAndCycleGetASchedule) {
  const DroneProfile profile = fixtures::test_profile();
  const StaticClearance c(profile, 0.05, 0.1);
  struct Case {
    std::vector<Eigen::Vector3d> starts, goals;
  };
  const std::vector<Case> cases{
      {{{1, 2, 1.5}, {3, 2, 1.5}}, {{3, 2, 1.5}, {1, 2, 1.5}}},                                    // head-on swap
      {{{1, 1, 1.5}, {2, 1, 1.5}, {1.5, 1.8, 1.5}}, {{2, 1, 1.5}, {1.5, 1.8, 1.5}, {1, 1, 1.5}}},  // a 3-cycle
      {{{1, 2, 1.5}, {2, 2, 1.5}}, {{3, 2, 1.5}, {2, 2, 1.5}}},  // parked on the path
  };
  for (const Case& k : cases) {
    const SequentialLegs seq = sequential_legs(c, k.starts, k.goals, Compatibility::Full, kRoom);
    EXPECT_GT(seq.detoured_drones + seq.parked_drones, 0);
    // No straight-line ordering exists, yet the legs schedule, and the joined flights validate.
    EXPECT_THROW(
        Formation(profile, rows(k.starts), rows(k.goals), GridSpec(0.1, 0.1), 1).schedule(Compatibility::Full, {}),
        std::runtime_error);
    const LegPlan plan = schedule_legs(profile, seq, Compatibility::Full, k.starts, k.goals);
    EXPECT_TRUE(plan.formation.validate(plan.start_times, Compatibility::Full, 0.02).valid);
  }
}

TEST(SequentialLegs, NoRoomNamesTheDrone) {
  const DroneProfile profile = fixtures::test_profile();
  const StaticClearance c(profile, 0.05, 0.1);
  // Two drones swap ends of a corridor too narrow to pass or park in.
  const Box corridor{Eigen::Vector3d(0, 0.9, 1.4), Eigen::Vector3d(4, 1.1, 1.6)};
  try {
    sequential_legs(c, {{1, 1, 1.5}, {3, 1, 1.5}}, {{3, 1, 1.5}, {1, 1, 1.5}}, Compatibility::Full, corridor);
    FAIL() << "expected no room";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no room for the detours: drone"), std::string::npos) << e.what();
  }
}

TEST(PathFootprint, CoversEveryInstantAndAgreesWithTheBruteForce) {
  const DroneProfile profile = fixtures::test_profile();
  const GridSpec grid(0.1, 0.1);
  std::mt19937_64 rng(7);
  for (int k = 0; k < 20; ++k) {
    auto p = [&] { return fixtures::random_point(rng, 1.5, 1.5, 0.5, 2.0); };
    const WaypointPath path = WaypointPath::step_aligned({p(), p(), p()}, profile.limits(), grid.step());
    ASSERT_TRUE(path.aligned_to(grid.step()));
    const Footprint fp = compute_footprint_path(profile, path, grid, true);
    EXPECT_EQ(fp.flight_steps, static_cast<std::int64_t>(std::ceil(path.duration() / grid.step() - 1e-9)));
    // The cell holding the drone's centre at any instant is reserved for that instant's step.
    for (double t = 0.0; t < path.duration(); t += 0.013) {
      const PackedCell c = pack(grid.key_of(path.position(t)));
      const std::int64_t step = static_cast<std::int64_t>(std::floor(t / grid.step()));
      const bool covered = std::any_of(fp.safety.begin(), fp.safety.end(), [&](const StepRun& r) {
        return r.cell == c && (r.first == StepRun::kBeforeStart || r.first <= step) &&
               (r.last == StepRun::kAfterArrival || r.last >= step);
      });
      ASSERT_TRUE(covered) << "path " << k << " t = " << t;
    }
    // Against a straight flight, the delays from the inverted index equal the paper's brute force.
    const Footprint line = compute_footprint(profile, StraightLineMotion(p(), p(), profile.limits()), grid, true);
    const DelayMatrix d = pairwise_delays({fp, line}, Compatibility::Full);
    for (auto [i, j] : {std::pair{0, 1}, std::pair{1, 0}}) {
      const auto reference = brute_force_delay(i == 0 ? fp : line, j == 0 ? fp : line, grid, Compatibility::Full);
      ASSERT_EQ(d.exists(i, j), reference.has_value()) << "path " << k;
      if (reference) EXPECT_EQ(d.at(i, j), *reference) << "path " << k;
    }
  }
}
