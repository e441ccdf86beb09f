// The smooth programme's pair geometry: gaps along the clearer direction, caps near poses, rows
// for both ends of a moving drone's stopping segment, and the pairs left out by the lower bound.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <vector>

#include "windres/motion/smooth_pairs.hpp"

using namespace windres;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

SmoothPairSettings settings() {
  SmoothPairSettings s;
  s.partial = {0.2, 0.2};
  s.full = {0.6, 0.7, 0.1, 0.3};
  s.level_band = 0.4;
  s.margin = 0.04;
  s.near = 0.15;
  s.prune_slack = 0.01;
  s.accept = 0.5;
  return s;
}

// Two drones, no caps, full separation, one sample per state.
SmoothPairs two_drones(int samples, std::vector<double> cap_radius = {}) {
  const std::size_t per_pair = 4 * samples;
  if (cap_radius.empty()) cap_radius.assign(per_pair, kInf);
  std::vector<std::uint8_t> both(per_pair, 0);
  return SmoothPairs(settings(), 2, samples, cap_radius, std::vector<double>(per_pair, kInf),
                     std::vector<double>(per_pair, 0.04), std::vector<double>(per_pair, 0.04), both,
                     std::vector<std::uint8_t>(4, 0));
}

struct States {
  std::vector<double> pos, vel, kappa;
  SampledDrones at() const { return {pos.data(), vel.data(), kappa.data(), 1, 2}; }
};

}  // namespace

TEST(SmoothPairs, StackedPairNeedsTheUpperDronesWindOnly) {
  const SmoothPairs pairs = two_drones(1);
  // Drone 0 one metre below drone 1, moving at 1 m/s; drone 1 hovers, then moves.
  States hover{{0, 0, 0, 0, 0, 1}, {1, 0, 0, 0, 0, 0}, {0, 0}};
  EXPECT_NEAR(pairs.gaps(0, hover.at(), {1})[0], 1.0 - 0.7, 1e-12);
  States moving{{0, 0, 0, 0, 0, 1}, {1, 0, 0, 1, 0, 0}, {0, 0}};
  EXPECT_NEAR(pairs.gaps(0, moving.at(), {1})[0], 1.0 - (0.7 + 0.3), 1e-12);
  // The gap is the same seen from either drone.
  EXPECT_NEAR(pairs.gaps(1, moving.at(), {0})[0], pairs.gaps(0, moving.at(), {1})[0], 1e-12);
}

TEST(SmoothPairs, LevelPairNeedsTheFasterDronesRadius) {
  const SmoothPairs pairs = two_drones(1);
  States level{{0, 0, 0, 2, 0, 0}, {0, 0, 0, 0, 1, 0}, {0, 0}};
  EXPECT_NEAR(pairs.gaps(0, level.at(), {1})[0], 2.0 - (0.6 + 0.1), 1e-12);
}

TEST(SmoothPairs, CapBoundsOnlyThePartAtRest) {
  const SmoothPairs pairs = two_drones(1, {0.3, 0.3, 0.3, 0.3});
  States level{{0, 0, 0, 0.5, 0, 0}, {1, 0, 0, 0, 0, 0}, {0, 0}};
  // At most 0.3 m at rest, plus the growth at 1 m/s.
  EXPECT_NEAR(pairs.gaps(0, level.at(), {1})[0], 0.5 - (0.3 + 0.1), 1e-12);
}

TEST(SmoothPairs, RowsKeepBothEndsOfAMovingDronesStoppingSegmentAway) {
  const SmoothPairs pairs = two_drones(1);
  // Drone 0 at x = 0 heading for drone 1 at x = 0.8 at 0.5 m/s, stopping 0.1 m ahead.
  States close{{0, 0, 0, 0.8, 0, 0}, {0.5, 0, 0, 0, 0, 0}, {0.2, 0}};
  const PairRows rows = pairs.rows(0, close.at());
  ASSERT_EQ(rows.lows.size(), 2u);
  EXPECT_EQ(rows.kappas, (std::vector<double>{0.0, 0.2}));
  for (int r = 0; r < 2; ++r) {
    EXPECT_NEAR(rows.weights[3 * r], -1.0, 1e-12);  // horizontal, away from drone 1
    EXPECT_NEAR(rows.lows[r], (0.6 + 0.05) - 0.8 + 0.04, 1e-12);
  }
  const auto [short_of_clear, short_of_accept] = pairs.shortfalls(0, close.at());
  EXPECT_NEAR(short_of_clear, 0.65 - 0.7, 1e-12);  // the stopping point at 0.7 m from drone 1
  EXPECT_NEAR(short_of_accept, 0.65 - 0.7 + 0.5 * 0.04, 1e-12);
  // At rest the stopping point is the drone: one row.
  States still{{0, 0, 0, 0.7, 0, 0}, {0, 0, 0, 0, 0, 0}, {0.2, 0}};
  EXPECT_EQ(pairs.rows(0, still.at()).lows.size(), 1u);
}

TEST(SmoothPairs, FarPairsAreLeftOutAndGiveNoRows) {
  const SmoothPairs pairs = two_drones(1);
  States far{{0, 0, 0, 3, 0, 0}, {1, 0, 0, -1, 0, 0}, {0.1, 0.1}};
  EXPECT_TRUE(pairs.near_drones(0, far.at()).empty());
  EXPECT_TRUE(pairs.rows(0, far.at()).lows.empty());
  const std::vector<double> all = pairs.all_shortfalls(far.at(), 2);
  EXPECT_EQ(all[0], -kInf);  // no pair near: nothing short
  States near{{0, 0, 0, 0.7, 0, 0}, {0, 0, 0, 0, 0, 0}, {0, 0}};
  EXPECT_EQ(pairs.near_drones(0, near.at()), std::vector<int>{1});
}

TEST(SmoothPairs, RefusesArraysOfTheWrongSize) {
  EXPECT_THROW(SmoothPairs(settings(), 2, 1, std::vector<double>(3, kInf), std::vector<double>(4, kInf),
                           std::vector<double>(4, 0.04), std::vector<double>(4, 0.04), std::vector<std::uint8_t>(4, 0),
                           std::vector<std::uint8_t>(4, 0)),
               std::invalid_argument);
}
