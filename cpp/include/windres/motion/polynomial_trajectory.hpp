#pragma once
// Piecewise polynomial trajectory, degree <= 7 per axis, coefficients in ascending powers of each
// piece's local time: the Crazyflie Poly4D / Crazyswarm CSV convention used in plan files.
#include <Eigen/Core>
#include <vector>

namespace windres {

struct PolynomialPiece {
  static constexpr int kCoefficients = 8;
  double duration = 0.0;
  Eigen::Matrix<double, 4, kCoefficients> coeffs = Eigen::Matrix<double, 4, kCoefficients>::Zero();  // x, y, z, yaw
};

class PolynomialTrajectory {
 public:
  PolynomialTrajectory() = default;
  // `hold` is the position before the first piece starts when there are no pieces.
  PolynomialTrajectory(std::vector<PolynomialPiece> pieces, Eigen::Vector3d hold);

  const std::vector<PolynomialPiece>& pieces() const { return pieces_; }
  double duration() const { return duration_; }
  // Evaluation at local time t (clamped to [0, duration]); derivative 0 position, 1 velocity, 2 acceleration.
  Eigen::Vector3d evaluate(double t, int derivative = 0) const;
  Eigen::Vector3d position(double t) const { return evaluate(t, 0); }
  Eigen::Vector3d velocity(double t) const { return evaluate(t, 1); }
  Eigen::Vector3d acceleration(double t) const { return evaluate(t, 2); }

 private:
  std::vector<PolynomialPiece> pieces_;
  std::vector<double> piece_starts_;
  Eigen::Vector3d hold_ = Eigen::Vector3d::Zero();
  double duration_ = 0.0;
};

}  // namespace windres
