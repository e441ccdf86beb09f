#pragma once
// Maximum wind speeds measured on a grid around a hovering drone (paper Sec. IV, Fig. 4: hand-held
// anemometer readings, maximum over probe angles), and the fit of the wind shape to them.
#include <vector>

#include "windres/geometry/vertical_solid.hpp"

namespace windres {

// Axisymmetric readings: speeds[i][j] at height heights[i] (m, relative to the drone centre, z up:
// negative below the drone) and horizontal distance radii[j] (m) from the drone's vertical axis.
struct WindReadings {
  std::vector<double> heights;
  std::vector<double> radii;
  std::vector<std::vector<double>> speeds;

  void check() const;  // throws std::invalid_argument naming the bad entry
  double grid_step_height() const;
  double grid_step_radius() const;
};

// Fit a union of one cylinder and one cone-frustum (stacked on the drone axis, plus a thin cap
// above the centre if readings there exceed the threshold) containing every reading whose speed
// exceeds `threshold`, padded by half a grid step (readings are samples of a continuous field).
// Of all such shapes the smallest volume is chosen, under the constraint that the shape stays
// star-shaped about the drone centre. Throws if no reading exceeds the threshold.
VerticalSolid fit_wind_shape(const WindReadings& readings, double threshold);

}  // namespace windres
