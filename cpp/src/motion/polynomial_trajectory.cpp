#include "windres/motion/polynomial_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace windres {

PolynomialTrajectory::PolynomialTrajectory(std::vector<PolynomialPiece> pieces, Eigen::Vector3d hold)
    : pieces_(std::move(pieces)), hold_(hold) {
  double t = 0.0;
  for (size_t k = 0; k < pieces_.size(); ++k) {
    const auto& p = pieces_[k];
    if (!(p.duration >= 0.0) || !std::isfinite(p.duration) || !p.coeffs.allFinite())
      throw std::invalid_argument("polynomial piece " + std::to_string(k) +
                                  ": duration must be >= 0 and coefficients finite");
    piece_starts_.push_back(t);
    t += p.duration;
  }
  duration_ = t;
}

Eigen::Vector3d PolynomialTrajectory::evaluate(double t, int derivative) const {
  if (pieces_.empty()) return derivative == 0 ? hold_ : Eigen::Vector3d::Zero();
  t = std::clamp(t, 0.0, duration_);
  size_t k = std::upper_bound(piece_starts_.begin(), piece_starts_.end(), t) - piece_starts_.begin();
  k = k == 0 ? 0 : k - 1;
  const auto& p = pieces_[k];
  const double tau = std::min(t - piece_starts_[k], p.duration);
  if (derivative > 0 && t >= duration_) return Eigen::Vector3d::Zero();  // at rest after the last piece
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  // Horner on the derivative's coefficients.
  for (int c = PolynomialPiece::kCoefficients - 1; c >= derivative; --c) {
    double factor = 1.0;
    for (int d = 0; d < derivative; ++d) factor *= static_cast<double>(c - d);
    out = out * tau + factor * p.coeffs.block<3, 1>(0, c);
  }
  return out;
}

}  // namespace windres
