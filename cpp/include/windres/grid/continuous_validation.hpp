#pragma once
// Continuous-time validation, independent of the reservation grid: sample every drone's polynomial
// trajectory densely and test the buffers' exact geometry (BufferShape: analytic for safety vs
// safety, FCL polytopes where wind shapes are involved). Used to verify grid-based plans and to
// check trajectories that are not straight lines (imported shows). The instants are shared among
// `threads` threads (0: the hardware threads); the report does not depend on how many.
#include <vector>

#include "windres/geometry/buffer_geometry.hpp"
#include "windres/grid/plan_validation.hpp"
#include "windres/motion/polynomial_trajectory.hpp"

namespace windres {

ValidationReport validate_continuous(const DroneProfile& profile, const std::vector<PolynomialTrajectory>& trajectories,
                                     const std::vector<double>& start_times, double sample_dt, Compatibility mode,
                                     bool report_wind_entries, int threads = 0);

}  // namespace windres
