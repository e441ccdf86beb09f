#pragma once
// What a controller sees at one simulation step (Sec. VIII, Experiment 1: the simulator "controlled
// the simulated drones by a controller that acts according to a timed formation plan ... or a
// baseline controller"), and what it answers: one tracking command per drone.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "windres/sim/drone_params.hpp"

namespace windres::sim {

struct WorldState {
  double t = 0.0;
  const std::vector<Eigen::Vector3d>& positions;
  const std::vector<Eigen::Vector3d>& velocities;
  const std::vector<Eigen::Vector3d>& goals;
  const std::vector<char>& scripted;  // 1 where the drone replays a trajectory (not controlled)
  const DroneParams& drone;
  int size() const { return static_cast<int>(positions.size()); }
};

// Reference for the tracking controller: position (if track_position), velocity and
// acceleration feed-forward.
struct Command {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  bool track_position = true;
};

// A controller computes commands for all drones each step (entries of scripted drones are ignored).
class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  virtual void command(const WorldState& world, std::vector<Command>& out) = 0;
  // True once the controller has nothing more to do at time t (a plan's last flight has ended);
  // reactive controllers are always "done" and rely on goal arrival. The simulator asks while it
  // steps parts of the swarm, possibly from several threads at once (never while command() runs).
  virtual bool done(double t) const {
    (void)t;
    return true;
  }
  // Reactive controllers can deadlock (every drone waiting); the simulator then stops the run.
  virtual bool reactive() const { return false; }
  // Trackers whose command for a drone depends only on the time and that drone say so, and give
  // it by command_one (for drones [begin, end) by command_range, one virtual call for many); the
  // simulator then asks for parts of the swarm at a time, in any order, possibly at once from
  // several threads (hence const). command() must still fill every entry (and check the count).
  virtual bool independent() const { return false; }
  virtual void command_one(double t, int drone, Command& out) const {
    (void)t;
    (void)drone;
    (void)out;
  }
  virtual void command_range(double t, int begin, int end, std::vector<Command>& out) const {
    for (int i = begin; i < end; ++i) command_one(t, i, out[i]);
  }
};

}  // namespace windres::sim
