#pragma once
// One simulation run, step by step. A step reads the current state and writes the next one:
// the neighbour lists (rebuilt when the skin is used up), the pair metrics of the current state,
// the controller's commands, the wind at every drone, the integration and what the stopping rules
// need of the new state. The swarm is cut into parts (a range of drones with a range of the
// pairs), each stepped on its own. Each thread of a team steps a block of consecutive parts, the
// blocks cut anew at each list build so that they took about equal times since the last one (the
// threads' cores need not be equally fast, nor the parts equally heavy: drones below others take
// more wind work); a thread then mostly reads what its own core wrote. Each part also records its
// drones' state, and each thread leaves its parts' findings in one place of its own. The threads
// meet once per step; after the meeting every thread plans the next step alike from what the
// blocks found (the stepping strategy: member_steps(), the only code that knows about the
// threads). The calling thread books the last step's pair metrics while the others step; what
// only it can do before a step (a whole-swarm controller's commands, the shared part of a list
// rebuild, a larger frame buffer) costs that step a second meeting. Every drone sums its sources
// in index order and every pair is booked once, so the result does not depend on the thread count.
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
  // What every member of the team decides alike about the step from `step`, from what the parts
  // found in the last one (and the calling thread booked before it).
  struct Plan {
    long step = 0;
    bool advance = false;  // the step is taken (else only the final state's pair metrics)
    bool deadlock = false;
    bool rebuild = false;  // the step rebuilds the candidate lists
    int diverged = -1;     // the first drone whose position stopped being finite in the last step
    double min_separation = 0.0;  // booked two steps back: the lists' and the cut's bound (larger is safe)
    double cut = 0.0;             // the pair cut (grid mode)
    long frame = -1;           // the recorded frame that the step's state fills, part by part (-1: none)
    bool grow_frames = false;  // the frame buffers grow before the step
    bool calling_thread_first = false;  // the calling thread has work before the step (a second meeting)
    Settling settling;
  };
  // What a member's block of parts found in a step, for the others.
  struct BlockStep {
    std::vector<ClosePair> close;  // the pairs closer than the separation radius, at the step's state
    RangeOutcome outcome;          // of the drones' step
    GoalProgress progress;         // of the drones at the next state
  };
  // What a member leaves for the others: its findings by the parity of the step (a step writes one
  // while the last step's is read), and the seconds it spent on its parts (the calling thread also
  // on its books) since the parts were last dealt; on cache lines of its own.
  struct alignas(64) Member {
    BlockStep steps[2];
    double parts = 0.0, books = 0.0;
  };
  // Drones [begin, end) and their lists, and one part of the pairs (of the grid's cells, or rows
  // [row_begin, row_end) of the all-pairs triangle).
  struct alignas(64) Part {
    int begin = 0, end = 0;
    int row_begin = 0, row_end = 0;
    ReceiverLists lists;
    NearPairs near;
  };
  // What the calling thread shares in a step, by its parity.
  struct alignas(64) Booked {
    double min_separation = 0.0;
  };
  void make_parts(int threads);
  void deal_parts();
  Plan first_plan();
  Plan next_plan(const Plan& last) const;
  void finish_plan(Plan& plan, const Drift* drift) const;
  void member_steps(int member, Plan plan);
  void step_block(int member, const Plan& plan);
  void prepare(const Plan& plan);
  void step_part(int k, const Plan& plan, BlockStep& found);
  void keep_books(const Plan& plan);
  void draw_noise(std::vector<Eigen::Vector3d>& noise);
  void book_pairs(long step);
  void size_frames(long frames);
  void record_range(long frame, const SwarmState& state, int begin, int end);
  void record_final(const Plan& last);
  void finish(const Plan& last);
  const SwarmState& state(long step) const { return states_[step & 1]; }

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
  std::vector<int> blocks_;  // member m steps parts [blocks_[m], blocks_[m + 1])
  std::vector<Member> members_;
  Booked booked_[2];
  SwarmState states_[2];  // by the parity of the step: the state at step k is states_[k & 1]
  std::vector<Command> commands_;
  std::vector<Eigen::Vector3d> noise_[2];   // by the parity of the step (empty without noise)
  std::vector<double> air_;                 // vertical air velocity by drone, this step
  std::vector<Eigen::Vector3d> estimates_;  // of the external acceleration (disturbance rejection)
  std::vector<long> wind_steps_;            // steps each drone spent in a wind buffer
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  long record_every_ = 1;
  long frames_first_ = 1;  // frames the buffers hold from the start (then doubled where a run needs more)
  Plan last_;  // the calling thread's plan of the final step
  RunResult res_;
};

}  // namespace windres::sim
