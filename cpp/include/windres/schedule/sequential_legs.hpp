#pragma once
// The detour construction (docs/planner.md, "Detours"): an order of flights, one drone at a time,
// in which every flight is clear of the other drones hovering where they are at that moment: at
// their starts if they have not flown yet, at their goals if they have, or at a parking spot. A
// flight's straight line is kept whenever it is clear; otherwise it gets a detour (path_search.hpp);
// a drone whose own position blocks another's goal (a permutation cycle, a head-on swap) first
// flies to a parking spot and later on from there, as two legs.
//
// Why this makes a schedule exist: with every later flight's start and every earlier flight's goal
// clear of a flight, its pairwise delays towards the later flights exist, so the order is a valid
// ordering for Theorem 1 and Algorithm 1 then only shortens it.
#include <string>
#include <vector>

#include "windres/schedule/pair_modes.hpp"
#include "windres/schedule/path_search.hpp"

namespace windres {

struct Leg {
  int drone = 0;
  std::vector<Eigen::Vector3d> waypoints;  // from, ..., to (two when straight)
};

struct SequentialOptions {
  PathSearchOptions path;
  int max_parks_per_drone = 2;
  int max_attempts = 12;  // constructions, each flying the drones stuck in the one before first
};

struct SequentialLegs {
  std::vector<Leg> legs;  // in a valid order; a drone's legs in flight order
  int detoured_drones = 0;
  int parked_drones = 0;
};

// Throws std::runtime_error naming the drones that cannot reach their goals and what blocks them.
SequentialLegs sequential_legs(const StaticClearance& clearance, const std::vector<Eigen::Vector3d>& starts,
                               const std::vector<Eigen::Vector3d>& goals, const PairModes& modes, const Box& room,
                               const SequentialOptions& options = {});

}  // namespace windres
