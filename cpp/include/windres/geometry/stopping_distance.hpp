#pragma once
// Stopping (overshoot) distance s(speed, elevation) of a drone given a stop command (paper Sec. IV,
// Fig. 3): a measured table, bilinear interpolation, and an upper envelope in speed so that a
// faster drone never gets a shorter buffer (needed for conservative footprints).
#include <vector>

namespace windres {

class StoppingDistanceTable {
 public:
  StoppingDistanceTable() = default;
  // speeds (m/s, increasing, first 0 allowed), elevations (rad, increasing, within [-pi/2, pi/2]),
  // distances[i][j] at speeds[i], elevations[j] (m, >= 0).
  StoppingDistanceTable(std::vector<double> speeds, std::vector<double> elevations,
                        std::vector<std::vector<double>> distances);

  // Distance at speed (clamped to the table; extrapolated linearly beyond the last speed) and
  // elevation angle (clamped). Non-decreasing in speed.
  double operator()(double speed, double elevation) const;

  const std::vector<double>& speeds() const { return speeds_; }
  const std::vector<double>& elevations() const { return elevations_; }
  const std::vector<std::vector<double>>& distances() const { return distances_; }

 private:
  std::vector<double> speeds_;
  std::vector<double> elevations_;
  std::vector<std::vector<double>> distances_;  // as given
  std::vector<std::vector<double>> envelope_;   // running max over speed
};

}  // namespace windres
