#pragma once
// Buffered Voronoi cells (Zhou et al. 2017, "Fast, on-line collision avoidance for dynamic vehicles
// using buffered Voronoi cells"), modelled on the Crazyflie firmware's collision_avoidance.c
// (Preiss 2020): in coordinates stretched by tall ellipsoid radii (downwash awareness) each peer
// adds the half-space "closer to me than to it, minus one ellipsoid radius"; a box of half-width
// horizon * max_speed bounds the step. The goal (position mode: "go to this position and stop") is
// moved into the cell by Dykstra's alternating projections; when the segment to the goal hits a
// cell wall within the side-step threshold, the goal is first shifted to the right
// (goal x z_up scaled by (1 - d / threshold)^2) so that head-on pairs pass each other. If the cell
// is empty the drone holds its last feasible set-point.
#include <Eigen/Core>
#include <vector>

#include "windres/sim/drone_params.hpp"
#include "windres/sim/world_state.hpp"

namespace windres::sim {

class BufferedVoronoi : public Controller {
 public:
  struct Options {
    Eigen::Vector3d ellipsoid_radii{0.3, 0.3, 0.9};  // firmware defaults (m)
    double horizon = 1.0;             // s
    double max_speed = 0.5;           // m/s (also capped by the profile's limits)
    double sidestep_threshold = 0.25; // m (0 disables the side-step)
    double tolerance = 1e-5;          // projection tolerance
    int max_iterations = 100;         // Dykstra iterations
    double gain = 2.0;                // 1/s: velocity command = gain * (set-point - p), saturated
    double arrive_radius = 0.05;      // m: position hold on the goal inside this distance
  };
  BufferedVoronoi(const DroneParams& drone, Options options);
  std::string name() const override { return "bvc"; }
  bool reactive() const override { return true; }
  void command(const WorldState& world, std::vector<Command>& out) override;

  // Cell of a drone at `self` among `peers`, as rows a^T x <= b in coordinates relative to self.
  void build_cell(const Eigen::Vector3d& self, const std::vector<Eigen::Vector3d>& peers,
                  std::vector<Eigen::Vector3d>& A, std::vector<double>& b) const;
  // Point of the polytope nearest to x (Dykstra); returns false if it did not converge.
  bool project(const Eigen::Vector3d& x, const std::vector<Eigen::Vector3d>& A, const std::vector<double>& b,
               Eigen::Vector3d& out) const;
  static bool inside(const Eigen::Vector3d& x, const std::vector<Eigen::Vector3d>& A, const std::vector<double>& b,
                     double tol);
  // Largest s with s * dir inside (from the origin, assumed inside); +inf if unbounded.
  static double ray_scale(const Eigen::Vector3d& dir, const std::vector<Eigen::Vector3d>& A,
                          const std::vector<double>& b);

 private:
  DroneParams drone_;
  Options opt_;
  std::vector<Eigen::Vector3d> last_feasible_;
  std::vector<char> initialised_;
};

}  // namespace windres::sim
