#include "aftc/design/comfort_synthesis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "aftc/config/config_error.hpp"
#include "aftc/model/iso2631.hpp"
#include "slicot.hpp"

namespace aftc {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kN0 = 0.1;  // ISO 8608 reference spatial frequency [1/m]
constexpr int kPadeSections = 24;

bool near_zero(const Matrix& m, double scale) { return m.size() == 0 || m.norm() <= 1e-9 * std::max(1.0, scale); }
}  // namespace

StateSpace second_order_section(double b2, double b1, double b0, double a2, double a1, double a0) {
  if (a2 == 0.0) throw std::invalid_argument("second_order_section: a2 must be non-zero");
  const double n2 = b2 / a2, n1 = b1 / a2, n0 = b0 / a2, d1 = a1 / a2, d0 = a0 / a2;
  StateSpace w;
  w.A = Matrix(2, 2);
  w.A << 0.0, 1.0, -d0, -d1;
  w.B = Matrix(2, 1);
  w.B << 0.0, 1.0;
  w.C = Matrix(1, 2);
  w.C << n0 - n2 * d0, n1 - n2 * d1;
  w.D = Matrix::Constant(1, 1, n2);
  return w;
}

StateSpace series(const StateSpace& g1, const StateSpace& g2) {
  g1.check_dimensions("series (first)");
  g2.check_dimensions("series (second)");
  if (g1.outputs() != g2.inputs()) throw std::invalid_argument("series: outputs of first != inputs of second");
  const Eigen::Index n1 = g1.states(), n2 = g2.states();
  StateSpace s;
  s.A = Matrix::Zero(n1 + n2, n1 + n2);
  s.A.topLeftCorner(n1, n1) = g1.A;
  s.A.bottomLeftCorner(n2, n1) = g2.B * g1.C;
  s.A.bottomRightCorner(n2, n2) = g2.A;
  s.B = Matrix(n1 + n2, g1.inputs());
  s.B << g1.B, g2.B * g1.D;
  s.C = Matrix(g2.outputs(), n1 + n2);
  s.C << g2.D * g1.C, g2.C;
  s.D = g2.D * g1.D;
  return s;
}

StateSpace iso2631_wk_state_space() {
  const auto sec = iso2631_wk_sections();
  auto ss = [](const Iso2631Section& q) { return second_order_section(q.b2, q.b1, q.b0, q.a2, q.a1, q.a0); };
  return series(series(ss(sec[0]), ss(sec[1])), series(ss(sec[2]), ss(sec[3])));
}

StateSpace wk_design_weight() {
  const double wz = 2 * kPi * 1.9, wp = 2 * kPi * 6.65, wt = 2 * kPi * 10.0, k = 0.451;
  // k (1 + s/wz)/(1 + s/wp) = k wp/wz (s + wz)/(s + wp) = k wp/wz (1 + (wz - wp)/(s + wp)).
  StateSpace lead{Matrix::Constant(1, 1, -wp), Matrix::Constant(1, 1, 1.0),
                  Matrix::Constant(1, 1, k * wp / wz * (wz - wp)), Matrix::Constant(1, 1, k * wp / wz)};
  StateSpace lag{Matrix::Constant(1, 1, -wt), Matrix::Constant(1, 1, wt), Matrix::Constant(1, 1, 1.0),
                 Matrix::Zero(1, 1)};
  return series(lead, lag);
}

StateSpace pade_delay(double tau_s, int sections) {
  if (!(tau_s > 0) || !std::isfinite(tau_s) || sections < 1) {
    throw std::invalid_argument("pade_delay: needs tau > 0 and at least one section");
  }
  // (1 - s a)/(1 + s a) = -1 + 2/(1 + s a), a = tau / (2 sections): x' = (u - x)/a, y = 2x - u.
  const double a = tau_s / (2.0 * sections);
  StateSpace one;
  one.A = Matrix::Constant(1, 1, -1.0 / a);
  one.B = Matrix::Constant(1, 1, 1.0 / a);
  one.C = Matrix::Constant(1, 1, 2.0);
  one.D = Matrix::Constant(1, 1, -1.0);
  StateSpace d = one;
  for (int k = 1; k < sections; ++k) d = series(d, one);
  return d;
}

RelativeModel build_relative_model(const HalfCarModel& m) {
  const double a = m.params.a, b = m.params.b;
  Matrix T = Matrix::Zero(kStates, kStates);
  T(0, 0) = 1; T(0, 2) = -a; T(0, 4) = -1;  // defl_f = zs - a phi - zuf
  T(1, 0) = 1; T(1, 2) = b;  T(1, 5) = -1;  // defl_r = zs + b phi - zur
  T(2, 4) = 1;                              // zuf (- zrf)
  T(3, 5) = 1;                              // zur (- zrr)
  T(4, 1) = 1; T(5, 3) = 1; T(6, 6) = 1; T(7, 7) = 1;
  RelativeModel r;
  r.T = T;
  const Matrix Ti = T.inverse();
  r.A = T * m.A * Ti;
  r.B = T * m.B;
  r.G = Matrix::Zero(kStates, kRoadInputs);
  r.G(2, 0) = -1;
  r.G(3, 1) = -1;
  r.C1 = m.C1 * Ti;
  r.C2 = m.C2 * Ti;
  r.D2 = m.D2;
  r.Ct = m.Ct * Ti;
  // xr = T x + G d must absorb the road completely: T Bd = Ar G, C1 Ti G = 0, C2 Ti G = 0, Dt = Ct Ti G.
  const double scale = m.A.norm() + m.Bd.norm() + m.Ct.norm();
  if (!near_zero(T * m.Bd - r.A * r.G, scale) || !near_zero(r.C1 * r.G, scale) || !near_zero(r.C2 * r.G, scale) ||
      !near_zero(m.Dt - r.Ct * r.G, scale)) {
    throw DesignError("build_relative_model: the road does not enter through the tyre deflections only");
  }
  return r;
}

std::array<double, 2> static_wheel_loads(const VehicleParams& p, double g) {
  const double l = p.a + p.b;
  return {g * (p.ms * p.b / l + p.muf), g * (p.ms * p.a / l + p.mur)};
}

double iso8608_velocity_intensity(double gq_m3, double speed_m_s) {
  return 2.0 * kPi * kPi * kN0 * kN0 * gq_m3 * speed_m_s;
}

GeneralizedPlant build_iso_generalized_plant(const HalfCarModel& model, const IsoDesignConfig& cfg) {
  const RelativeModel r = build_relative_model(model);
  const StateSpace W = wk_design_weight();
  constexpr int nx = kStates, nwk = 2, nl = kInputs, n = nx + nwk + nl;
  constexpr int nr = 3, nd = nr + nl, nv = kMeasurements, nu = kInputs, nz = 8, ny = kMeasurements;
  constexpr int iw = nx, il = nx + nwk, iu = nd + nv;  // state and input offsets
  GeneralizedPlant gp;
  gp.disturbance_inputs = nd;
  gp.noise_inputs = nv;
  gp.control_inputs = nu;
  gp.performance_outputs = nz;
  gp.measurements = ny;
  StateSpace& P = gp.P;
  P.A = Matrix::Zero(n, n);
  P.B = Matrix::Zero(n, nd + nv + nu);
  P.C = Matrix::Zero(nz + ny, n);
  P.D = Matrix::Zero(nz + ny, nd + nv + nu);
  const double road = std::sqrt(iso8608_velocity_intensity(cfg.road_gq_m3, cfg.road_speed_m_s));
  const Matrix acc_x = r.C2.row(0), acc_u = r.D2.row(0);
  P.A.topLeftCorner(nx, nx) = r.A;
  P.A.block(iw, 0, nwk, nx) = W.B * acc_x;
  P.A.block(iw, iw, nwk, nwk) = W.A;
  P.B.block(0, 0, nx, 1) = road * r.G * Vector::Ones(kRoadInputs);  // the same road on both wheels
  P.B.block(0, 1, nx, kRoadInputs) = road * r.G;                     // independent wheel inputs
  // Slow loads x_l' = wl (sigma sqrt(2/wl) w_l - x_l): RMS sigma, added to the actuator forces.
  const double wl = 2 * kPi * cfg.load_corner_hz;
  P.A.block(il, il, nl, nl) = -wl * Matrix::Identity(nl, nl);
  P.B.block(il, nr, nl, nl) = cfg.load_rms_n * std::sqrt(2.0 * wl) * Matrix::Identity(nl, nl);
  P.B.block(0, iu, nx, nu) = r.B;
  P.A.block(0, il, nx, nl) = r.B;
  P.B.block(iw, iu, nwk, nu) = W.B * acc_u;
  P.A.block(iw, il, nwk, nl) = W.B * acc_u;

  const double cref = cfg.comfort_ref_m_s2;
  P.C.block(kIsoComfort, 0, 1, nx) = W.D(0, 0) * acc_x / cref;
  P.C.block(kIsoComfort, iw, 1, nwk) = W.C / cref;
  P.D.block(kIsoComfort, iu, 1, nu) = W.D(0, 0) * acc_u / cref;
  P.C.block(kIsoComfort, il, 1, nl) = W.D(0, 0) * acc_u / cref;
  P.C.block(kIsoPitch, 0, 1, nx) = cfg.pitch_arm_m * r.C2.row(1) / cref;
  P.D.block(kIsoPitch, iu, 1, nu) = cfg.pitch_arm_m * r.D2.row(1) / cref;
  P.C.block(kIsoPitch, il, 1, nl) = cfg.pitch_arm_m * r.D2.row(1) / cref;
  for (int k = 0; k < 2; ++k) {
    P.C.block(kIsoDeflF + k, 0, 1, nx) = r.C2.row(2 + k) / cfg.deflection_ref_m[k];
    P.C.block(kIsoTyreF + k, 0, 1, nx) = r.Ct.row(k) / cfg.tyre_load_ref_n[k];
    P.D(kIsoForceF + k, iu + k) = 1.0 / cfg.force_ref_n;
  }
  P.C.block(nz, 0, ny, nx) = r.C1;
  for (int i = 0; i < ny; ++i) P.D(nz + i, nd + i) = cfg.sensor_noise_density[i] / std::sqrt(2.0);
  P.check_dimensions("ISO generalized plant");
  return with_actuator_lag(gp, model.actuator_time_constant_s);
}

Matrix lyapunov_covariance(const Matrix& A, const Matrix& Q) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n || Q.rows() != n || Q.cols() != n) throw std::invalid_argument("lyapunov_covariance: dimensions");
  if (n == 0) return Matrix::Zero(0, 0);
  const double abscissa = spectral_abscissa(A);
  if (!(abscissa < 0)) {
    throw DesignError("lyapunov_covariance: A is not Hurwitz (max Re(eig) = " + std::to_string(abscissa) + ")");
  }
  Matrix a = A, u(n, n), x = -0.5 * (Q + Q.transpose());
  std::vector<double> wr(n), wi(n), dwork(std::max(1, 4 * n * n + 16 * n));
  std::vector<int> iwork(std::max(1, n * n));
  const int ldwork = static_cast<int>(dwork.size());
  double scale = 1, sep = 0, ferr = 0;
  int info = -999;
  // TRANA = 'T': op(A) = A', so the equation op(A)' X + X op(A) = scale C reads A X + X A' = scale C.
  sb03md_("C", "X", "N", "T", &n, a.data(), &n, u.data(), &n, x.data(), &n, &scale, &sep, &ferr, wr.data(),
          wi.data(), iwork.data(), dwork.data(), &ldwork, &info, 1, 1, 1, 1);
  if (info != 0 || !(scale > 0)) throw DesignError("SLICOT SB03MD failed with INFO = " + std::to_string(info));
  Matrix P = x / scale;
  P = 0.5 * (P + P.transpose()).eval();
  const double residual = (A * P + P * A.transpose() + Q).norm();
  if (!(residual <= 1e-8 * (2 * A.norm() * P.norm() + Q.norm()))) {
    throw DesignError("lyapunov_covariance: residual " + std::to_string(residual) + " too large");
  }
  return P;
}

double h2_norm(const StateSpace& sys) {
  sys.check_dimensions("h2_norm");
  if (!near_zero(sys.D, sys.C.norm() + sys.B.norm())) {
    throw DesignError("h2_norm: the system has a direct feedthrough (infinite H2 norm)");
  }
  const Matrix P = lyapunov_covariance(sys.A, sys.B * sys.B.transpose());
  return std::sqrt(std::max(0.0, (sys.C * P * sys.C.transpose()).trace()));
}

namespace {
StateSpace road_only(const GeneralizedPlant& gp, const StateSpace& loop) {
  return StateSpace{loop.A, loop.B.leftCols(gp.disturbance_inputs), loop.C, loop.D.leftCols(gp.disturbance_inputs)};
}

Vector output_rms(const StateSpace& sys) {
  const Matrix P = lyapunov_covariance(sys.A, sys.B * sys.B.transpose());
  return (sys.C * P * sys.C.transpose()).diagonal().cwiseMax(0.0).cwiseSqrt();
}
}  // namespace

Vector iso_output_rms(const GeneralizedPlant& gp, const Controller* K, IsoRoad road, double rear_delay_s) {
  StateSpace sys = K ? road_only(gp, close_loop(gp, *K)) : passive_loop(gp);  // [both, front, rear, loads]
  if (road == IsoRoad::Delayed) {
    // front road velocity = w, rear = Pade-delayed w.
    const StateSpace d = pade_delay(rear_delay_s, kPadeSections);
    const Eigen::Index nd = d.states(), n = sys.states();
    StateSpace c;
    c.A = Matrix::Zero(nd + n, nd + n);
    c.A.topLeftCorner(nd, nd) = d.A;
    c.A.bottomLeftCorner(n, nd) = sys.B.col(2) * d.C;
    c.A.bottomRightCorner(n, n) = sys.A;
    c.B = Matrix(nd + n, 1);
    c.B << d.B, sys.B.col(1) + sys.B.col(2) * d.D;
    c.C = Matrix::Zero(sys.outputs(), nd + n);
    c.C.rightCols(n) = sys.C;
    c.D = Matrix::Zero(sys.outputs(), 1);
    return output_rms(c);
  }
  const int first = road == IsoRoad::Identical ? 0 : road == IsoRoad::Independent ? 1 : 3;
  const int count = road == IsoRoad::Identical ? 1 : 2;
  sys.B = sys.B.middleCols(first, count).eval();
  sys.D = sys.D.middleCols(first, count).eval();
  return output_rms(sys);
}

namespace {
int sb10hd_controller(const GeneralizedPlant& gp, Controller& K, double rcond[4]) {
  const StateSpace& P = gp.P;
  const int n = static_cast<int>(P.states()), m = static_cast<int>(P.inputs()), np = static_cast<int>(P.outputs());
  const int ncon = gp.control_inputs, nmeas = gp.measurements;
  Matrix A = P.A, B = P.B, C = P.C, D = P.D;
  K = Controller::zeros(n, nmeas, ncon);
  const int q = std::max({m - ncon, ncon, np - nmeas, nmeas});
  // The documented upper bound 2Q(3Q+2N) + max(1, Q(Q+max(N,5)+1), N(14N+12+2Q)+5), doubled.
  const int ldwork = 2 * (2 * q * (3 * q + 2 * n) + std::max({1, q * (q + std::max(n, 5) + 1), n * (14 * n + 12 + 2 * q) + 5}));
  std::vector<double> dwork(ldwork);
  std::vector<int> iwork(std::max(2 * n, n * n)), bwork(2 * n);
  const double tol = 0.0;
  int info = -999;
  sb10hd_(&n, &m, &np, &ncon, &nmeas, A.data(), &n, B.data(), &n, C.data(), &np, D.data(), &np, K.Ac.data(), &n,
          K.Bc.data(), &n, K.Cc.data(), &ncon, K.Dc.data(), &ncon, rcond, &tol, iwork.data(), dwork.data(), &ldwork,
          bwork.data(), &info);
  return info;
}
}  // namespace

H2Result synthesize_h2_controller(const GeneralizedPlant& gp) {
  if (!near_zero(gp.P.D.topLeftCorner(gp.performance_outputs, gp.disturbance_inputs + gp.noise_inputs), 1.0)) {
    throw DesignError("H2 synthesis: D11 must be zero");
  }
  H2Result r;
  const int info = sb10hd_controller(gp, r.K, r.rcond);
  if (info != 0) throw DesignError("H2 synthesis: SLICOT SB10HD failed with INFO = " + std::to_string(info));
  const StateSpace cl = close_loop(gp, r.K);
  r.spectral_abscissa = spectral_abscissa(cl.A);
  if (!(r.spectral_abscissa < 0)) {
    throw DesignError("H2 synthesis: closed loop unstable (max Re(eig) = " + std::to_string(r.spectral_abscissa) + ")");
  }
  r.cost = h2_norm(cl);
  r.cost_road = h2_norm(road_only(gp, cl));
  r.passive_cost = h2_norm(passive_loop(gp));
  return r;
}

namespace {
/// RMS of the four constrained outputs (defl f/r, tyre f/r) relative to passive, the largest over
/// the road models of the bounds: the same road on both wheels, and the rear delayed at each
/// constraint speed.
std::array<double, 4> constrained_ratios(const HalfCarModel& model, const GeneralizedPlant& gp, const Controller& K,
                                         const IsoDesignConfig& cfg) {
  std::array<double, 4> ratio{0, 0, 0, 0};
  const double wheelbase = model.params.a + model.params.b;
  const double delays[3] = {0.0, wheelbase / cfg.constraint_speeds_m_s[0], wheelbase / cfg.constraint_speeds_m_s[1]};
  const int out[4] = {kIsoDeflF, kIsoDeflR, kIsoTyreF, kIsoTyreR};
  for (double delay : delays) {
    const IsoRoad road = delay > 0 ? IsoRoad::Delayed : IsoRoad::Identical;
    const Vector cl = iso_output_rms(gp, &K, road, delay), pa = iso_output_rms(gp, nullptr, road, delay);
    for (int i = 0; i < 4; ++i) ratio[i] = std::max(ratio[i], cl(out[i]) / pa(out[i]));
  }
  // Deflection under slow loads: the controller must not soften the suspension's static stiffness.
  const Vector cl = iso_output_rms(gp, &K, IsoRoad::Load), pa = iso_output_rms(gp, nullptr, IsoRoad::Load);
  for (int i = 0; i < 2; ++i) ratio[i] = std::max(ratio[i], cl(out[i]) / pa(out[i]));
  return ratio;
}
std::array<double, 4> bounds(const IsoDesignConfig& c) {
  return {c.max_deflection_vs_passive, c.max_deflection_vs_passive, c.max_tyre_load_vs_passive,
          c.max_tyre_load_vs_passive};
}
}  // namespace

bool iso_variance_bounds_met(const HalfCarModel& model, const Controller& K, const IsoDesignConfig& cfg) {
  const auto ratio = constrained_ratios(model, build_iso_generalized_plant(model, cfg), K, cfg);
  const auto bound = bounds(cfg);
  for (int i = 0; i < 4; ++i) {
    if (!(ratio[i] <= bound[i] * (1 + 1e-3))) return false;
  }
  return true;
}

IsoDesignConfig constrain_iso_references(const HalfCarModel& model, const IsoDesignConfig& cfg) {
  IsoDesignConfig c = cfg;
  const auto bound = bounds(cfg);
  double previous_comfort = -1;
  for (int it = 0; it < 300; ++it) {
    const GeneralizedPlant gp = build_iso_generalized_plant(model, c);
    const Controller K = synthesize_h2_controller(gp).K;
    const auto ratio = constrained_ratios(model, gp, K, c);
    double comfort = 0;  // comfort part of the cost, both road models
    for (IsoRoad road : {IsoRoad::Identical, IsoRoad::Independent}) {
      const Vector rms = iso_output_rms(gp, &K, road);
      comfort += rms(kIsoComfort) * rms(kIsoComfort) + rms(kIsoPitch) * rms(kIsoPitch);
    }
    // Converged: every bound met and the comfort no longer changing (the inactive bounds' weights
    // have become irrelevant, the active ones sit on their bounds).
    bool met = true;
    for (int i = 0; i < 4; ++i) met = met && ratio[i] <= bound[i] * (1 + 1e-3);
    if (met && previous_comfort > 0 && std::abs(comfort - previous_comfort) <= 1e-5 * comfort) return c;
    previous_comfort = comfort;
    std::array<double*, 4> ref{&c.deflection_ref_m[0], &c.deflection_ref_m[1], &c.tyre_load_ref_n[0],
                               &c.tyre_load_ref_n[1]};
    // weight = 1/ref^2 <- weight (rms/bound)^1.4 (Skelton's output-variance-constrained update, damped).
    for (int i = 0; i < 4; ++i) *ref[i] /= std::pow(ratio[i] / bound[i], 0.7);
  }
  throw DesignError("ISO design: the output-variance-constrained iteration did not converge in 300 steps "
                    "(bounds on deflection/tyre load against passive may be infeasible)");
}

StationaryFigures stationary_figures(const HalfCarModel& model, const Controller* K, const RandomRoadSpectrum& road,
                                     double tau) {
  if (!(road.speed_m_s > 0) || !(road.roughness_gq_m3 > 0) || !(road.rear_delay_s >= 0) ||
      !(road.white_noise_intensity > 0)) {
    throw std::invalid_argument("stationary_figures: speed, roughness and noise intensity must be > 0, delay >= 0");
  }
  if (!(tau >= 0) || !std::isfinite(tau)) throw std::invalid_argument("stationary_figures: actuator tau must be >= 0");
  const double v = road.speed_m_s;
  const double gq = road.roughness_gq_m3;
  const double w_intensity = road.white_noise_intensity;
  const StateSpace W = iso2631_wk_state_space();
  const int nk = K ? static_cast<int>(K->Ac.rows()) : 0, na = tau > 0 ? kInputs : 0;
  const StateSpace delay = road.rear_delay_s > 0 ? pade_delay(road.rear_delay_s, kPadeSections)
                                             : StateSpace{Matrix::Zero(0, 0), Matrix::Zero(0, 1), Matrix::Zero(1, 0),
                                                          Matrix::Identity(1, 1)};
  const int np = static_cast<int>(delay.states());
  const int iq = 0, ip = 1, ix = ip + np, ia = ix + kStates, ik = ia + na, iw = ik + nk;
  const int n = iw + static_cast<int>(W.states());
  Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, 1);
  Matrix U = Matrix::Zero(kInputs, n);  // commanded force as a function of the state
  if (K) {
    U.block(0, ik, kInputs, nk) = K->Cc;
    U.block(0, ix, kInputs, kStates) = K->Dc * model.C1;
  }
  Matrix F = U;  // applied force
  if (na) {
    F.setZero();
    F.block(0, ia, kInputs, kInputs) = Matrix::Identity(kInputs, kInputs);
    A.block(ia, 0, na, n) = U / tau;
    A.block(ia, ia, na, na) -= Matrix::Identity(na, na) / tau;
  }
  A(iq, iq) = -2 * kPi * road.cutoff_per_m * v;
  B(iq, 0) = 2 * kPi * kN0 * std::sqrt(gq * v);
  // Road heights d = R [q; xp]: front q, rear Cp xp + Dp q (delayed) or q.
  Matrix R = Matrix::Zero(kRoadInputs, n);
  R(0, iq) = 1.0;
  R(1, iq) = delay.D(0, 0);
  R.block(1, ip, 1, np) = delay.C;
  A.block(ip, ip, np, np) = delay.A;
  A.block(ip, iq, np, 1) = delay.B;
  A.block(ix, 0, kStates, n) += model.B * F + model.Bd * R;
  A.block(ix, ix, kStates, kStates) += model.A;
  if (K) {
    A.block(ik, ik, nk, nk) = K->Ac;
    A.block(ik, ix, nk, kStates) = K->Bc * model.C1;
  }
  auto physical = [&](int row) {  // z row (halfcar_model C2/D2) as a function of the loop state
    Matrix c = model.D2.row(row) * F;
    c.block(0, ix, 1, kStates) += model.C2.row(row);
    return c;
  };
  const Matrix acc = physical(0);
  A.block(iw, 0, W.states(), n) += W.B * acc;
  A.block(iw, iw, W.states(), W.states()) += W.A;
  Matrix aw = Matrix::Zero(1, n);
  aw.block(0, iw, 1, W.states()) = W.C;
  aw += W.D(0, 0) * acc;

  StationaryFigures f;
  f.spectral_abscissa = spectral_abscissa(A);
  f.stable = f.spectral_abscissa < 0;
  if (!f.stable) return f;
  const Matrix P = lyapunov_covariance(A, w_intensity * B * B.transpose());
  auto rms_of = [&](const Matrix& row) { return std::sqrt(std::max(0.0, (row * P * row.transpose())(0, 0))); };
  f.wk_rms = rms_of(aw);
  f.zs_ddot_rms = rms_of(acc);
  f.phi_ddot_rms = rms_of(physical(1));
  for (int k = 0; k < 2; ++k) {
    f.defl_rms[k] = rms_of(physical(2 + k));
    Matrix t = model.Dt.row(k) * R;
    t.block(0, ix, 1, kStates) += model.Ct.row(k);
    f.tyre_load_rms[k] = rms_of(t);
    f.force_rms[k] = rms_of(F.row(k));
  }
  return f;
}

}  // namespace aftc
