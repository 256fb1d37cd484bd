// Continuous-time state-space systems  x' = A x + B u,  y = C x + D u  and the few operations
// the design needs. Plain data; dimensions are checked by check_dimensions().
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>

namespace aftc {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

struct StateSpace {
  Matrix A, B, C, D;

  Eigen::Index states() const { return A.rows(); }
  Eigen::Index inputs() const { return B.cols(); }
  Eigen::Index outputs() const { return C.rows(); }

  /// Throws std::invalid_argument naming `what` if A, B, C, D do not fit together.
  void check_dimensions(const std::string& what) const;

  /// Frequency response G(jw) = C (jw I - A)^-1 B + D.
  Eigen::MatrixXcd frequency_response(double omega_rad_s) const;
};

/// Largest real part of the eigenvalues of A (< 0 means asymptotically stable).
double spectral_abscissa(const Matrix& A);

/// Eigenvalues of A.
Eigen::VectorXcd eigenvalues(const Matrix& A);

}  // namespace aftc
