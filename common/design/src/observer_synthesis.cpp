#include "aftc/design/observer_synthesis.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "aftc/config/config_error.hpp"
#include "slicot.hpp"

namespace aftc {

StateSpace observer_error_system(const AugmentedFaultModel& aug, const Matrix& L, double eps_obs) {
  const Eigen::Index n = aug.Aef.rows(), nw = aug.Fe.cols(), ny = aug.Ce.rows();
  StateSpace e;
  e.A = aug.Aef - L * aug.Ce;
  e.B = Matrix::Zero(n, nw + ny);
  e.B.leftCols(nw) = aug.Fe;
  e.B.rightCols(ny) = -eps_obs * L;
  e.C = aug.Cef;
  e.D = Matrix::Zero(aug.Cef.rows(), nw + ny);
  return e;
}

Matrix riccati_observer_gain(const AugmentedFaultModel& aug, double beta, double eps_obs) {
  if (!(beta > 0) || !(eps_obs > 0) || !std::isfinite(beta) || !std::isfinite(eps_obs)) {
    throw std::invalid_argument("riccati_observer_gain: beta and eps_obs must be finite and > 0");
  }
  const int n = static_cast<int>(aug.Aef.rows());
  // Dual (filter) problem: A := Aef' so that SB02MD's  A'X + X A + Q - X G X = 0  reads
  //   Aef Y + Y Aef' + Fe Fe' - Y G Y = 0.
  Matrix A = aug.Aef.transpose();
  Matrix G = aug.Ce.transpose() * aug.Ce / (eps_obs * eps_obs) -
             aug.Cef.transpose() * aug.Cef / (beta * beta);
  Matrix Q = aug.Fe * aug.Fe.transpose();
  const Matrix G_in = G, Q_in = Q;
  const int lda = n, ldg = n, ldq = n, lds = 2 * n, ldu = 2 * n;
  double rcond = 0;
  std::vector<double> wr(2 * n), wi(2 * n), S(4 * n * n), U(4 * n * n);
  std::vector<int> iwork(2 * n), bwork(2 * n);
  const int ldwork = 8 * 6 * n;
  std::vector<double> dwork(ldwork);
  int info = -999;
  sb02md_("C", "D", "U", "G", "S", &n, A.data(), &lda, G.data(), &ldg, Q.data(), &ldq, &rcond,
          wr.data(), wi.data(), S.data(), &lds, U.data(), &ldu, iwork.data(), dwork.data(), &ldwork,
          bwork.data(), &info, 1, 1, 1, 1, 1);
  if (info != 0) {
    throw DesignError("observer Riccati (SLICOT SB02MD) failed with INFO = " + std::to_string(info) +
                      " (beta too small for eps_obs?)");
  }
  // SB02MD returns the full symmetric solution in Q (UPLO only selects the triangle read).
  Matrix Y = Q.selfadjointView<Eigen::Upper>();
  const Eigen::SelfAdjointEigenSolver<Matrix> es(Y);
  const double lam_max = es.eigenvalues().maxCoeff();
  if (es.eigenvalues().minCoeff() < -1e-8 * std::max(1.0, lam_max)) {
    throw DesignError("observer Riccati solution is not positive semidefinite (min eigenvalue " +
                      std::to_string(es.eigenvalues().minCoeff()) + "): no H-infinity filter for beta = " +
                      std::to_string(beta));
  }
  const Matrix At = aug.Aef.transpose();
  const Matrix residual = At.transpose() * Y + Y * At + Q_in - Y * G_in * Y;
  const double scale = (Y * G_in * Y).norm() + Q_in.norm();
  if (!(residual.norm() <= 1e-6 * scale)) {
    throw DesignError("observer Riccati residual too large: " + std::to_string(residual.norm() / scale));
  }
  return Y * aug.Ce.transpose() / (eps_obs * eps_obs);
}

ObserverResult synthesize_observer(const AugmentedFaultModel& aug, const ObserverDesignConfig& cfg) {
  ObserverResult r;
  r.beta = cfg.beta;
  r.method = cfg.method;
  if (cfg.method == ObserverMethod::User) throw DesignError("observer method user: the gain is read from its file (aftc-design --observer-file)");
  r.L = cfg.method == ObserverMethod::Riccati
            ? riccati_observer_gain(aug, cfg.beta, cfg.eps_obs)
            : lmi_observer_gain(aug, cfg.beta, cfg.eps_obs, cfg.lmi_gain_weight);
  if (!r.L.allFinite()) throw DesignError("observer gain L is not finite");
  const StateSpace e = observer_error_system(aug, r.L, cfg.eps_obs);
  const Eigen::VectorXcd poles = eigenvalues(e.A);
  r.spectral_abscissa = poles.real().maxCoeff();
  r.fastest_pole_rad_s = poles.cwiseAbs().maxCoeff();
  if (!(r.spectral_abscissa < 0)) {
    throw DesignError("observer error system unstable: max Re(eig(Aef - L Ce)) = " +
                      std::to_string(r.spectral_abscissa));
  }
  r.error_norm = hinf_norm_ab13dd(e);
  // The peak can sit at very low frequency (a near-marginal mode): sweep from 1e-7 rad/s.
  r.error_norm_sweep =
      hinf_norm_sweep(e, 1e-7, std::max(1e5, 10.0 * r.fastest_pole_rad_s), 60).norm;
  if (!(r.error_norm.norm < cfg.beta)) {
    throw DesignError("observer verification failed: ||T_f~w||_inf = " +
                      std::to_string(r.error_norm.norm) + " >= beta = " + std::to_string(cfg.beta));
  }
  if (std::abs(r.error_norm_sweep - r.error_norm.norm) > 1e-3 * r.error_norm.norm + 1e-9) {
    throw DesignError("observer verification: AB13DD norm " + std::to_string(r.error_norm.norm) +
                      " and frequency sweep " + std::to_string(r.error_norm_sweep) + " disagree");
  }
  return r;
}

}  // namespace aftc
