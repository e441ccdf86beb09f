#pragma once
// One step of a range of drones (semi-implicit Euler): each controlled drone tracks its command
// within the profile's limits, pushed by the downwash and the noise, with disturbance rejection;
// each scripted drone moves to its trajectory's next sample. A drone's step reads only its own
// state, so ranges can be stepped in any order.
#include <Eigen/Core>
#include <vector>

#include "windres/sim/downwash_model.hpp"
#include "windres/sim/drift.hpp"
#include "windres/sim/simulator.hpp"
#include "windres/sim/step_settings.hpp"
#include "windres/sim/swarm_state.hpp"

namespace windres::sim {

// What a range's step found: the drift since the last build of the neighbour lists, and the first
// drone whose position stopped being finite (-1: none).
struct RangeOutcome {
  Drift drift;
  int diverged = -1;
  void merge(const RangeOutcome& o) {
    drift.merge(o.drift);
    if (o.diverged >= 0 && (diverged < 0 || o.diverged < diverged)) diverged = o.diverged;
  }
};

// The external accelerations of one step, by drone: the vertical air velocity of the downwash and
// the noise (empty without noise).
struct Disturbances {
  const std::vector<double>& air;
  const std::vector<Eigen::Vector3d>& noise;
};

class Integrator {
 public:
  Integrator(const StepSettings& settings, const Scenario& scenario, const SimConfig& config,
             const DownwashModel& model);

  // The state at t1 of drones [begin, end) from `now` into `next`; the estimates of the external
  // acceleration (disturbance rejection) are updated in place. The drift is measured against
  // `reference` (grid mode; null: none).
  RangeOutcome step(const SwarmState& now, SwarmState& next, int begin, int end, const std::vector<Command>& commands,
                    const Disturbances& external, std::vector<Eigen::Vector3d>& estimates, double t1,
                    const SwarmState* reference) const;

 private:
  const StepSettings& s_;
  const Scenario& scenario_;
  const SimConfig& cfg_;
  const DownwashModel& model_;
  bool rejection_;
  double rejection_gain_;
};

}  // namespace windres::sim
