#include "windres/sim/tracking_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace windres::sim {

void TrackingGains::check() const {
  for (double g : {kp_horizontal, kd_horizontal, kp_vertical, kd_vertical})
    if (!(g >= 0.0) || !std::isfinite(g))
      throw std::invalid_argument("tracking gains must be finite and >= 0, got " + std::to_string(g));
}

TrackingGains TrackingGains::from_frequency(double omega_h, double zeta_h, double omega_v, double zeta_v) {
  TrackingGains g;
  g.kp_horizontal = omega_h * omega_h;
  g.kd_horizontal = 2.0 * zeta_h * omega_h;
  g.kp_vertical = omega_v * omega_v;
  g.kd_vertical = 2.0 * zeta_v * omega_v;
  g.check();
  return g;
}

}  // namespace windres::sim
