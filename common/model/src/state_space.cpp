#include "aftc/model/state_space.hpp"

#include <Eigen/Eigenvalues>
#include <stdexcept>

namespace aftc {

void StateSpace::check_dimensions(const std::string& what) const {
  const auto n = A.rows();
  if (A.cols() != n || B.rows() != n || C.cols() != n || D.rows() != C.rows() ||
      D.cols() != B.cols()) {
    throw std::invalid_argument(what + ": inconsistent state-space dimensions (A " +
                                std::to_string(A.rows()) + "x" + std::to_string(A.cols()) + ", B " +
                                std::to_string(B.rows()) + "x" + std::to_string(B.cols()) + ", C " +
                                std::to_string(C.rows()) + "x" + std::to_string(C.cols()) + ", D " +
                                std::to_string(D.rows()) + "x" + std::to_string(D.cols()) + ")");
  }
}

Eigen::MatrixXcd StateSpace::frequency_response(double omega_rad_s) const {
  const auto n = A.rows();
  Eigen::MatrixXcd jwI_minus_A = -A.cast<std::complex<double>>();
  jwI_minus_A.diagonal().array() += std::complex<double>(0.0, omega_rad_s);
  Eigen::MatrixXcd X = jwI_minus_A.partialPivLu().solve(B.cast<std::complex<double>>());
  if (n == 0) return D.cast<std::complex<double>>();
  return C.cast<std::complex<double>>() * X + D.cast<std::complex<double>>();
}

Eigen::VectorXcd eigenvalues(const Matrix& A) {
  Eigen::EigenSolver<Matrix> es(A, false);
  return es.eigenvalues();
}

double spectral_abscissa(const Matrix& A) {
  if (A.rows() == 0) return -std::numeric_limits<double>::infinity();
  return eigenvalues(A).real().maxCoeff();
}

}  // namespace aftc
