#include "aftc/design/controller_synthesis.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "aftc/design/comfort_synthesis.hpp"
#include "aftc/config/config_error.hpp"
#include "slicot.hpp"

namespace aftc {

namespace {

/// W(s) = (s^2 + n1 s + n0)/(s^2 + d1 s + d0).
StateSpace second_order_weight(double n1, double n0, double d1, double d0) {
  return second_order_section(1.0, n1, n0, 1.0, d1, d0);
}

}  // namespace

GeneralizedPlant build_paper_generalized_plant(const HalfCarModel& model, const Matrix& M,
                                               const ControllerDesignConfig& cfg) {
  const StateSpace W1 = second_order_weight(314.2, 987.0, 43.98, 987.0);
  const StateSpace W2 = second_order_weight(50.27, 25.72, 7.037, 25.72);
  constexpr int nx = kStates, nw = 4, nv = kMeasurements, nu = kInputs;
  constexpr int n = nx + 2 + 2, nz = kPerformanceOutputs, ny = kMeasurements;

  // Physical disturbance = Sw * w_n: [d; f~].
  Matrix Sw_d = Matrix::Zero(2, 2), Sw_f = Matrix::Zero(2, 2);
  Sw_d.diagonal() << cfg.Sw[0], cfg.Sw[1];
  Sw_f.diagonal() << cfg.Sw[2], cfg.Sw[3];
  Matrix B1x(nx, nw);
  B1x << model.Bd * Sw_d, model.B * M * Sw_f;
  Matrix D1z = Matrix::Zero(nz, nw);  // z = C2 x + D1z w_n + D2 u
  D1z.rightCols(2) = model.D2 * M * Sw_f;

  GeneralizedPlant gp;
  StateSpace& P = gp.P;
  P.A = Matrix::Zero(n, n);
  P.B = Matrix::Zero(n, nw + nv + nu);
  P.C = Matrix::Zero(nz + ny, n);
  P.D = Matrix::Zero(nz + ny, nw + nv + nu);

  P.A.topLeftCorner(nx, nx) = model.A;
  P.B.block(0, 0, nx, nw) = B1x;
  P.B.block(0, nw + nv, nx, nu) = model.B;

  const StateSpace* weights[2] = {&W1, &W2};
  for (int k = 0; k < 2; ++k) {
    const StateSpace& W = *weights[k];
    const int r = nx + 2 * k;  // weight state rows
    P.A.block(r, 0, 2, nx) = W.B * model.C2.row(k);
    P.A.block(r, r, 2, 2) = W.A;
    P.B.block(r, 0, 2, nw) = W.B * D1z.row(k);
    P.B.block(r, nw + nv, 2, nu) = W.B * model.D2.row(k);
    // weighted output k
    P.C.block(k, 0, 1, nx) = W.D(0, 0) * model.C2.row(k);
    P.C.block(k, r, 1, 2) = W.C;
    P.D.block(k, 0, 1, nw) = W.D(0, 0) * D1z.row(k);
    P.D.block(k, nw + nv, 1, nu) = W.D(0, 0) * model.D2.row(k);
  }
  for (int k = 2; k < nz; ++k) {
    P.C.block(k, 0, 1, nx) = model.C2.row(k);
    P.D.block(k, 0, 1, nw) = D1z.row(k);
    P.D.block(k, nw + nv, 1, nu) = model.D2.row(k);
  }
  for (int k = 0; k < nz; ++k) {  // Sz scaling
    P.C.row(k) *= cfg.Sz[k];
    P.D.row(k) *= cfg.Sz[k];
  }
  P.C.block(nz, 0, ny, nx) = model.C1;
  P.D.block(nz, nw, ny, nv) = cfg.eps_reg * Matrix::Identity(ny, nv);
  P.check_dimensions("generalized plant");
  return with_actuator_lag(gp, model.actuator_time_constant_s);
}

GeneralizedPlant with_actuator_lag(const GeneralizedPlant& gp, double tau_s) {
  if (!(tau_s > 0)) return gp;
  const StateSpace& P = gp.P;
  const Eigen::Index n = P.states(), nu = gp.control_inputs, na = n + nu, p = P.outputs();
  const Eigen::Index m1 = gp.disturbance_inputs + gp.noise_inputs, iu = m1;
  GeneralizedPlant a = gp;
  StateSpace& Q = a.P;
  Q.A = Matrix::Zero(na, na);
  Q.A.topLeftCorner(n, n) = P.A;
  Q.A.topRightCorner(n, nu) = P.B.middleCols(iu, nu);
  Q.A.bottomRightCorner(nu, nu) = -Matrix::Identity(nu, nu) / tau_s;
  Q.B = Matrix::Zero(na, P.inputs());
  Q.B.topLeftCorner(n, m1) = P.B.leftCols(m1);
  Q.B.block(n, iu, nu, nu) = Matrix::Identity(nu, nu) / tau_s;
  Q.C = Matrix::Zero(p, na);
  Q.C.leftCols(n) = P.C;
  Q.D = P.D;
  for (Eigen::Index r = 0; r < p; ++r) {
    const bool effort_penalty = r < gp.performance_outputs && P.C.row(r).isZero(0.0);
    if (effort_penalty) continue;
    Q.C.block(r, n, 1, nu) = P.D.block(r, iu, 1, nu);
    Q.D.block(r, iu, 1, nu).setZero();
  }
  Q.check_dimensions("generalized plant with actuator lag");
  return a;
}

StateSpace close_loop(const GeneralizedPlant& gp, const Controller& K) {
  const StateSpace& P = gp.P;
  const int n = static_cast<int>(P.states());
  const int nk = static_cast<int>(K.Ac.rows());
  const int m1 = gp.disturbance_inputs + gp.noise_inputs, m2 = gp.control_inputs;
  const int p1 = gp.performance_outputs, p2 = gp.measurements;
  const Matrix A = P.A, B1 = P.B.leftCols(m1), B2 = P.B.rightCols(m2);
  const Matrix C1 = P.C.topRows(p1), C2 = P.C.bottomRows(p2);
  const Matrix D11 = P.D.topLeftCorner(p1, m1), D12 = P.D.topRightCorner(p1, m2);
  const Matrix D21 = P.D.bottomLeftCorner(p2, m1);
  StateSpace cl;
  cl.A = Matrix(n + nk, n + nk);
  cl.A << A + B2 * K.Dc * C2, B2 * K.Cc, K.Bc * C2, K.Ac;
  cl.B = Matrix(n + nk, m1);
  cl.B << B1 + B2 * K.Dc * D21, K.Bc * D21;
  cl.C = Matrix(p1, n + nk);
  cl.C << C1 + D12 * K.Dc * C2, D12 * K.Cc;
  cl.D = D11 + D12 * K.Dc * D21;
  return cl;
}

StateSpace passive_loop(const GeneralizedPlant& gp) {
  const StateSpace& P = gp.P;
  return StateSpace{P.A, P.B.leftCols(gp.disturbance_inputs),
                    P.C.topRows(gp.performance_outputs),
                    P.D.topLeftCorner(gp.performance_outputs, gp.disturbance_inputs)};
}

int sb10fd_central_controller(const GeneralizedPlant& gp, double gamma, Controller& K,
                              double rcond[4]) {
  const StateSpace& P = gp.P;
  const int n = static_cast<int>(P.states());
  const int m = static_cast<int>(P.inputs());
  const int np = static_cast<int>(P.outputs());
  const int ncon = gp.control_inputs, nmeas = gp.measurements;
  Matrix A = P.A, B = P.B, C = P.C, D = P.D;
  K = Controller::zeros(n, nmeas, ncon);
  const int lda = n, ldb = n, ldc = np, ldd = np, ldak = n, ldbk = n, ldck = ncon, lddk = ncon;
  const double tol = 0.0;  // default rank tolerance
  const int liwork = std::max(2 * std::max({n, m - ncon, np - nmeas, ncon}), n * n);
  std::vector<int> iwork(liwork);
  const int ldwork = 60000;  // far above the documented minimum (~3000 for this plant)
  std::vector<double> dwork(ldwork);
  std::vector<int> bwork(2 * n);
  int info = -999;
  sb10fd_(&n, &m, &np, &ncon, &nmeas, &gamma, A.data(), &lda, B.data(), &ldb, C.data(), &ldc,
          D.data(), &ldd, K.Ac.data(), &ldak, K.Bc.data(), &ldbk, K.Cc.data(), &ldck, K.Dc.data(),
          &lddk, rcond, &tol, iwork.data(), dwork.data(), &ldwork, bwork.data(), &info);
  return info;
}

HinfResult synthesize_hinf_controller(const HalfCarModel& model, const Matrix& M,
                                      const ControllerDesignConfig& cfg) {
  return synthesize_hinf_controller(build_paper_generalized_plant(model, M, cfg), cfg);
}

HinfResult synthesize_hinf_controller(const GeneralizedPlant& gp, const ControllerDesignConfig& cfg) {
  HinfResult r;
  r.passive_norm = hinf_norm_ab13dd(passive_loop(gp)).norm;

  // A gamma is accepted when SB10FD succeeded, the closed loop is stable and its verified norm <= gamma.
  auto accepted = [&](double gamma, Controller& K, double rcond[4], HinfNorm& norm) {
    ++r.sb10fd_calls;
    if (sb10fd_central_controller(gp, gamma, K, rcond) != 0) return false;
    const StateSpace cl = close_loop(gp, K);
    if (!(spectral_abscissa(cl.A) < 0.0)) return false;
    try {
      norm = hinf_norm_ab13dd(cl);
    } catch (const DesignError&) {
      return false;
    }
    return norm.norm <= gamma;
  };

  Controller K;
  double rcond[4];
  HinfNorm norm;
  double hi = std::max(1.0, 2.0 * r.passive_norm);
  while (!accepted(hi, K, rcond, norm)) {
    hi *= 2.0;
    if (hi > 1e8) {
      throw DesignError("Controller I synthesis: no gamma up to 1e8 gives a stable closed loop "
                        "with verified norm below gamma (check the vehicle parameters/weights)");
    }
  }
  double lo = 0.0;
  while (hi - lo > cfg.bisection_rel_tol * hi) {
    const double mid = 0.5 * (lo + hi);
    if (accepted(mid, K, rcond, norm)) hi = mid; else lo = mid;
  }
  r.gamma_opt = hi;
  r.gamma = cfg.gamma_backoff * r.gamma_opt;
  if (!accepted(r.gamma, r.K, r.sb10fd_rcond, r.closed_loop)) {
    throw DesignError("Controller I synthesis: the central controller at gamma = " +
                      std::to_string(r.gamma) + " failed verification (unstable or norm > gamma)");
  }
  const StateSpace cl = close_loop(gp, r.K);
  r.closed_loop_spectral_abscissa = spectral_abscissa(cl.A);
  r.closed_loop_sweep = hinf_norm_sweep(cl, 1e-3, 1e5).norm;
  StateSpace physical = cl;
  physical.B = cl.B.leftCols(gp.disturbance_inputs);
  physical.D = cl.D.leftCols(gp.disturbance_inputs);
  r.closed_loop_no_noise = hinf_norm_ab13dd(physical).norm;
  return r;
}

}  // namespace aftc
