#include "aftc/design/anti_windup.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "aftc/config/config_error.hpp"
#include "aftc/model/state_space.hpp"
#include "slicot.hpp"

namespace aftc {

namespace {

/// X of Ac X + X Ac' + I - X Cc' Cc X / rho^2 = 0 (SB02MD on A := Ac'); false if SB02MD fails.
bool filter_riccati(const Controller& K, double rho, Matrix& X) {
  const int n = static_cast<int>(K.Ac.rows());
  Matrix A = K.Ac.transpose();
  Matrix G = K.Cc.transpose() * K.Cc / (rho * rho);
  Matrix Q = Matrix::Identity(n, n);
  const int lda = n, ldg = n, ldq = n, lds = 2 * n, ldu = 2 * n;
  double rcond = 0;
  std::vector<double> wr(2 * n), wi(2 * n), S(4 * n * n), U(4 * n * n), dwork(8 * 6 * n);
  std::vector<int> iwork(2 * n), bwork(2 * n);
  const int ldwork = static_cast<int>(dwork.size());
  int info = -999;
  sb02md_("C", "D", "U", "G", "S", &n, A.data(), &lda, G.data(), &ldg, Q.data(), &ldq, &rcond, wr.data(),
          wi.data(), S.data(), &lds, U.data(), &ldu, iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1,
          1, 1, 1);
  if (info != 0) return false;
  X = Q.selfadjointView<Eigen::Upper>();
  return X.allFinite();
}

}  // namespace

AntiWindupGain design_anti_windup(const Controller& K, double max_speed_rad_s) {
  if (K.Ac.rows() < 1 || K.Cc.rows() != 2 || K.Cc.cols() != K.Ac.rows()) {
    throw std::invalid_argument("design_anti_windup: Controller I must have n >= 1 states and 2 outputs");
  }
  if (!(max_speed_rad_s > 0) || !std::isfinite(max_speed_rad_s)) {
    throw std::invalid_argument("design_anti_windup: max_speed_rad_s must be finite and > 0");
  }
  const double own_speed = eigenvalues(K.Ac).cwiseAbs().maxCoeff();
  const double cap = std::max(max_speed_rad_s, own_speed);
  AntiWindupGain best;
  bool found = false;
  // From weak (large rho) to strong conditioning: keep the strongest within the speed cap.
  for (double log_rho = 6.0; log_rho >= -6.0; log_rho -= 0.25) {
    const double rho = std::pow(10.0, log_rho);
    Matrix X;
    if (!filter_riccati(K, rho, X)) continue;
    const Matrix Lc = X * K.Cc.transpose() / (rho * rho);
    const Eigen::VectorXcd poles = eigenvalues(K.Ac - Lc * K.Cc);
    const double abscissa = poles.real().maxCoeff(), fastest = poles.cwiseAbs().maxCoeff();
    if (!(abscissa < 0) || !Lc.allFinite()) continue;
    if (found && fastest > cap) break;
    best = AntiWindupGain{Lc, fastest, abscissa, rho};
    found = true;
  }
  if (!found) throw DesignError("anti-windup: no conditioning gain makes Ac - Lc Cc stable (SLICOT SB02MD)");
  return best;
}

}  // namespace aftc
