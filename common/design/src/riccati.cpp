#include "riccati.hpp"

#include <stdexcept>
#include <vector>

#include "aftc/config/config_error.hpp"
#include "slicot.hpp"

namespace aftc {

Matrix solve_care(const Matrix& A_in, const Matrix& G_in, const Matrix& Q_in, const std::string& what) {
  const int n = static_cast<int>(A_in.rows());
  if (A_in.cols() != n || G_in.rows() != n || G_in.cols() != n || Q_in.rows() != n || Q_in.cols() != n) {
    throw std::invalid_argument(what + ": Riccati matrices must be square of one size");
  }
  Matrix A = A_in, G = 0.5 * (G_in + G_in.transpose()), Q = 0.5 * (Q_in + Q_in.transpose());
  const int lda = n, ldg = n, ldq = n, lds = 2 * n, ldu = 2 * n;
  double rcond = 0;
  std::vector<double> wr(2 * n), wi(2 * n), S(4 * n * n), U(4 * n * n), dwork(48 * n);
  std::vector<int> iwork(2 * n), bwork(2 * n);
  const int ldwork = static_cast<int>(dwork.size());
  int info = -999;
  sb02md_("C", "D", "U", "G", "S", &n, A.data(), &lda, G.data(), &ldg, Q.data(), &ldq, &rcond, wr.data(), wi.data(),
          S.data(), &lds, U.data(), &ldu, iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1);
  if (info != 0) throw DesignError(what + ": Riccati equation (SLICOT SB02MD) failed with INFO = " + std::to_string(info));
  const Matrix X = Q.selfadjointView<Eigen::Upper>();
  const Matrix residual = Q_in + A_in.transpose() * X + X * A_in - X * G_in * X;
  const double scale = Q_in.norm() + 2 * (A_in.transpose() * X).norm() + (X * G_in * X).norm();
  if (!X.allFinite() || !(residual.norm() <= 1e-8 * scale)) {
    throw DesignError(what + ": Riccati residual " + std::to_string(residual.norm() / scale) + " of its scale");
  }
  return X;
}

}  // namespace aftc
