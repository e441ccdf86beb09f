#pragma once
// One simulation run, step by step. A step reads the current state and writes the next one:
// the neighbour lists (rebuilt when the skin is used up), the pair metrics of the current state,
// the controller's commands, the wind at every drone and the integration; then the pair metrics
// are booked, the state recorded and the stopping rules asked. The swarm is cut into parts (a
// range of drones with a range of the pairs), each stepped on its own; take_step() hands the parts
// to the threads, and is the only code that knows about them. Every drone sums its sources in
// index order and every pair is seen once, so the result does not depend on the thread count.
#include <Eigen/Core>
#include <memory>
#include <random>
#include <vector>

#include "windres/parallel.hpp"
#include "windres/sim/downwash_model.hpp"
#include "windres/sim/integrator.hpp"
#include "windres/sim/neighbor_lists.hpp"
#include "windres/sim/pair_metrics.hpp"
#include "windres/sim/run_result.hpp"
#include "windres/sim/simulator.hpp"
#include "windres/sim/step_settings.hpp"
#include "windres/sim/stopping_rules.hpp"
#include "windres/sim/swarm_state.hpp"
#include "windres/sim/wind_field.hpp"
#include "windres/sim/world_state.hpp"

namespace windres::sim {

class Simulation {
 public:
  // scenario and config must be checked, and outlive the simulation.
  Simulation(const Scenario& scenario, Controller& controller, const SimConfig& config);
  RunResult run();

 private:
  // Drones [begin, end) and their lists, one part of the pairs (of the grid's cells, or rows
  // [row_begin, row_end) of the all-pairs triangle) with its close pairs this step, and what the
  // drones' last step found.
  struct Part {
    int begin = 0, end = 0;
    int row_begin = 0, row_end = 0;
    ReceiverLists lists;
    NearPairs near;
    std::vector<ClosePair> close;
    RangeOutcome outcome;
  };
  void make_parts(int threads);
  void give_commands(long step);
  bool prepare_lists();
  void take_step(long step, bool advance);
  void step_part(Part& part, int k, long step, bool advance, bool rebuild, double cut);
  void book_pairs(long step);
  void check_finite(long step) const;
  void reserve_recording();
  void record(double t);
  void finish(long steps);

  const Scenario& sc_;
  Controller& controller_;
  const SimConfig& cfg_;
  const DownwashModel model_;
  const StepSettings s_;
  const bool independent_;  // the controller commands each drone from the time alone (command_range)
  NeighborLists lists_;
  WindField wind_;
  Integrator integrator_;
  StoppingRules stopping_;
  PairBook pair_book_;
  std::unique_ptr<WorkerTeam> team_;
  std::vector<Part> parts_;
  SwarmState now_, next_;
  std::vector<Command> commands_;
  std::vector<Eigen::Vector3d> noise_;      // of this step (empty without noise)
  std::vector<double> air_;                 // vertical air velocity by drone, this step
  std::vector<Eigen::Vector3d> estimates_;  // of the external acceleration (disturbance rejection)
  std::vector<long> wind_steps_;            // steps each drone spent in a wind buffer
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  long record_every_ = 1;
  RunResult res_;
};

}  // namespace windres::sim
