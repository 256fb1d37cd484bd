#include "aftc/design/wheelbase_preview.hpp"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "aftc/config/config_error.hpp"
#include "aftc/design/comfort_synthesis.hpp"
#include "aftc/model/discretize.hpp"
#include "aftc/model/sampled_gains.hpp"
#include "riccati.hpp"

namespace aftc {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kRearRoadColumn = 2;  // build_iso_generalized_plant: [both wheels, front, rear, ...]

/// The LQ preview of the ISO plant (see the header) into g; checks K's output against F.
void design_preview_law(const GeneralizedPlant& gp, double road_scale, const Controller& K, PreviewGains& g) {
  const int nz = gp.performance_outputs, nu = gp.control_inputs;
  const Matrix& A = gp.P.A;
  const Matrix B2 = gp.P.B.rightCols(nu), C1 = gp.P.C.topRows(nz), D12 = gp.P.D.topRows(nz).rightCols(nu);
  const Matrix R = D12.transpose() * D12, Ri = R.inverse();
  const Matrix At = A - B2 * Ri * D12.transpose() * C1;
  const Matrix Q = C1.transpose() * (Matrix::Identity(nz, nz) - D12 * Ri * D12.transpose()) * C1;
  const Matrix X = solve_care(At, B2 * Ri * B2.transpose(), Q, "wheelbase preview (control)");
  const Matrix F = -Ri * (B2.transpose() * X + D12.transpose() * C1);
  if (K.Cc.rows() != F.rows() || K.Cc.cols() != F.cols() || !((K.Cc - F).norm() <= 1e-6 * F.norm()) ||
      !(K.Dc.norm() <= 1e-9 * F.norm())) {
    throw DesignError("wheelbase preview: Controller I is not the observer-based H2 controller of the ISO plant "
                      "(its output matrix differs from the LQ gain F)");
  }
  const Matrix Gr = gp.P.B.col(kRearRoadColumn) / road_scale;
  g.kernel_A = (A + B2 * F).transpose();
  g.kernel_in = X * Gr;
  g.kernel_out = -Ri * B2.transpose();
  g.known_input = Matrix(A.rows(), nu + 1);
  g.known_input << B2, Gr;
}

/// The estimate's response to the front road height, zhat/zrf (j w) = road_output (jw I - Aest)^-1
/// Le C1 (jw I - A)^-1 G_f jw (the force known): fitted as g exp(-j w delay) over 0.5-10 Hz
/// (least squares on the phase through the origin, g the mean magnitude).
void fit_estimator_delay(const RelativeModel& r, PreviewGains& g) {
  using C = std::complex<double>;
  const Eigen::Index ne = g.estimator_A.rows();
  const Eigen::MatrixXcd Le = g.estimator_B.rightCols(kMeasurements).cast<C>();
  double sum_wphi = 0, sum_ww = 0, sum_mag = 0;
  constexpr int kPoints = 24;
  for (int i = 0; i < kPoints; ++i) {
    const double w = 2 * kPi * 0.5 * std::pow(20.0, i / (kPoints - 1.0));
    const C s(0, w);
    const Eigen::MatrixXcd x = (s * Eigen::MatrixXcd::Identity(kStates, kStates) - r.A.cast<C>())
                                   .partialPivLu().solve(r.G.col(0).cast<C>()) * s;
    const Eigen::MatrixXcd xe = (s * Eigen::MatrixXcd::Identity(ne, ne) - g.estimator_A.cast<C>())
                                    .partialPivLu().solve(Le * (r.C1.cast<C>() * x));
    const C t = (g.road_output.row(0).cast<C>() * xe)(0, 0);
    sum_wphi += w * std::arg(t);
    sum_ww += w * w;
    sum_mag += std::abs(t);
  }
  g.estimator_delay_s = -sum_wphi / sum_ww;
  g.estimator_gain = sum_mag / kPoints;
  if (!(g.estimator_gain > 0.5 && g.estimator_gain < 2) || !(g.estimator_delay_s >= 0 && g.estimator_delay_s < 0.1)) {
    throw DesignError("wheelbase preview: the road estimator does not follow the road (gain " +
                      std::to_string(g.estimator_gain) + ", delay " + std::to_string(g.estimator_delay_s) + " s over 0.5-10 Hz)");
  }
}

/// The front road estimator (see the header) into g.
void design_road_estimator(const HalfCarModel& model, const VehicleConfig& config, PreviewGains& g) {
  const IsoDesignConfig& iso = config.design.controller.iso;
  const RelativeModel r = build_relative_model(model);
  const double tau = model.actuator_time_constant_s;
  const int nl = tau > 0 ? kInputs : 0, nr = kRoadInputs, ne = kStates + nr + nl, ir = kStates, il = kStates + nr;
  const double w0 = 2 * kPi * config.design.preview.road_corner_hz;
  // Each wheel's road height as road.hpp's random road: zr' = -w0 zr + c w, E[w w'] = delta (unit
  // intensity), c^2 = 2 pi^2 n0^2 Gq v the road's velocity intensity at the design speed.
  const double c = std::sqrt(iso8608_velocity_intensity(iso.road_gq_m3, iso.road_speed_m_s));
  Matrix Ae = Matrix::Zero(ne, ne), Bf = Matrix::Zero(ne, kInputs), Ge = Matrix::Zero(ne, nr);
  Ae.topLeftCorner(kStates, kStates) = r.A;
  Ae.block(0, ir, kStates, nr) = -w0 * r.G;  // xr' += G zr' = G (-w0 zr + c w)
  Ae.block(ir, ir, nr, nr) = -w0 * Matrix::Identity(nr, nr);
  Ge.topRows(kStates) = c * r.G;
  Ge.block(ir, 0, nr, nr) = c * Matrix::Identity(nr, nr);
  if (nl > 0) {
    Ae.block(0, il, kStates, nl) = r.B;
    Ae.block(il, il, nl, nl) = -Matrix::Identity(nl, nl) / tau;
    Bf.block(il, 0, nl, kInputs) = Matrix::Identity(nl, kInputs) / tau;
  } else {
    Bf.topRows(kStates) = r.B;
  }
  Matrix Ce = Matrix::Zero(kMeasurements, ne);
  Ce.leftCols(kStates) = r.C1;
  Matrix Vi = Matrix::Zero(kMeasurements, kMeasurements);
  for (int i = 0; i < kMeasurements; ++i) Vi(i, i) = 2.0 / (iso.sensor_noise_density[i] * iso.sensor_noise_density[i]);
  const Matrix P = solve_care(Ae.transpose(), Ce.transpose() * Vi * Ce, Ge * Ge.transpose(), "wheelbase preview (estimator)");
  const Matrix Le = P * Ce.transpose() * Vi;
  g.estimator_A = Ae - Le * Ce;
  g.estimator_B = Matrix(ne, kInputs + kMeasurements);
  g.estimator_B << Bf, Le;
  g.estimator_C = Ce;
  g.road_output = Matrix::Zero(2, ne);
  g.road_output(0, ir) = 1.0;
  g.road_output(1, ir + 1) = 1.0;
  const double abscissa = spectral_abscissa(g.estimator_A);
  if (!(abscissa < 0)) {
    throw DesignError("wheelbase preview: the road estimator is not stable (max Re(eig) = " + std::to_string(abscissa) + ")");
  }
  fit_estimator_delay(r, g);
}

}  // namespace

PreviewGains design_wheelbase_preview(const HalfCarModel& model, const VehicleConfig& config, const Controller& K) {
  const IsoDesignConfig& iso = config.design.controller.iso;
  PreviewGains g;
  g.horizon_s = config.design.preview.horizon_s;
  g.wheelbase_m = config.vehicle.a + config.vehicle.b;
  design_preview_law(build_iso_generalized_plant(model, iso),
                     std::sqrt(iso8608_velocity_intensity(iso.road_gq_m3, iso.road_speed_m_s)), K, g);
  design_road_estimator(model, config, g);
  return g;
}

double perfect_preview_h2_cost(const GeneralizedPlant& gp, const PreviewGains& p, double h2_cost) {
  const int nz = gp.performance_outputs, nu = gp.control_inputs;
  const Matrix D12 = gp.P.D.topRows(nz).rightCols(nu);
  const Eigen::LLT<Matrix> R(D12.transpose() * D12);
  const double q = gp.P.B.col(kRearRoadColumn).squaredNorm() / p.known_input.col(nu).squaredNorm();  // b_r = sqrt(q) Gr
  constexpr double dt = 1e-3;
  const long steps = std::lround(p.horizon_s / dt);
  const Matrix step = discretize_zoh(StateSpace{p.kernel_A, Matrix::Zero(p.kernel_A.rows(), 1),
                                                Matrix::Zero(1, p.kernel_A.rows()), Matrix::Zero(1, 1)}, dt).Ad;
  Matrix v = p.kernel_in;
  double reduction = 0;
  for (long j = 0; j <= steps; ++j) {
    const double w = (j == 0 || j == steps) ? 0.5 : 1.0;
    const Matrix k = R.matrixU() * (p.kernel_out * v);  // R^(1/2) kernel(s) with R = U' U
    reduction += w * dt * q * k.squaredNorm();
    v = step * v;
  }
  if (!(reduction < h2_cost * h2_cost)) {
    throw DesignError("wheelbase preview: the perfect preview would remove more than the whole H2 cost (inconsistent gains)");
  }
  return std::sqrt(h2_cost * h2_cost - reduction);
}

namespace {

/// The sampled loop matrix: [plant (+ lag); Controller I; estimator; delay line of N samples], as
/// WheelbasePreview runs it (aftc/runtime/wheelbase_preview.hpp) with the weight 1.
Matrix sampled_preview_loop(const LoopGains& gains, double rate_hz, int N) {
  const HalfCarModel model = build_halfcar_model(gains.config);
  const DiscreteStateSpace plant = discretize_zoh(vehicle_with_actuator(model), 1.0 / rate_hz);
  const DiscreteStateSpace k = sampled_controller(gains, rate_hz);
  const SampledPreview p = sampled_preview(gains, rate_hz);
  const Eigen::Index np = plant.Ad.rows(), nc = k.Ad.rows(), ne = p.estimator.Ad.rows();
  const Eigen::Index ic = np, ie = np + nc, is = np + nc + ne, nt = is + N;
  const int J = std::min<int>(N - 1, static_cast<int>(p.taps.cols()) - 1);
  // z[k-N+j]: the front road height estimate j samples after the one the rear meets now, as a row of z.
  auto height_row = [&](int j) {
    Matrix row = Matrix::Zero(1, nt);
    if (j == N) {
      row.middleCols(ie, ne) = p.road_output.row(0);
    } else {
      row(0, is + (N - 1 - j)) = 1.0;
    }
    return row;
  };
  const double scale = rate_hz / gains.preview.estimator_gain;
  auto velocity_row = [&](int j) -> Matrix { return (height_row(j + 1) - height_row(j)) * scale; };
  Matrix Up = Matrix::Zero(kInputs, nt);  // u_p = Up z
  for (int j = 0; j <= J; ++j) Up += p.taps.col(j) * velocity_row(j);
  const Matrix Y = [&] { Matrix m = Matrix::Zero(kMeasurements, nt); m.leftCols(np) = plant.C; return m; }();
  Matrix U = Up;  // u = C xc + D y + u_p
  U.middleCols(ic, nc) += k.C;
  U += k.D * Y;
  Matrix Z = Matrix::Zero(nt, nt);
  Z.topRows(np) = plant.Bd * U;
  Z.topLeftCorner(np, np) += plant.Ad;
  Z.middleRows(ic, nc) = k.Bd * Y + p.known.leftCols(kInputs) * Up + p.known.col(kInputs) * (N >= 2 ? velocity_row(0) : Matrix::Zero(1, nt));
  Z.block(ic, ic, nc, nc) += k.Ad;
  Z.middleRows(ie, ne) = p.estimator.Bd.leftCols(kInputs) * U + p.estimator.Bd.rightCols(kMeasurements) * Y;
  Z.block(ie, ie, ne, ne) += p.estimator.Ad;
  if (N > 0) {
    Z.row(is).middleCols(ie, ne) = p.road_output.row(0);
    for (int i = 1; i < N; ++i) Z(is + i, is + i - 1) = 1.0;
  }
  return Z;
}

}  // namespace

std::vector<PreviewLoopCheck> verify_preview_loop(const LoopGains& gains, double rate_hz,
                                                  const std::vector<double>& speeds_m_s) {
  if (!gains.preview.given()) throw std::invalid_argument("verify_preview_loop: the gains have no wheelbase preview");
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("verify_preview_loop: rate must be > 0");
  std::vector<PreviewLoopCheck> checks;
  for (double v : speeds_m_s) {
    if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument("verify_preview_loop: speeds must be > 0");
    PreviewLoopCheck c;
    c.speed_m_s = v;
    c.delay_samples = preview_delay_samples(gains.preview, v, rate_hz);
    const Matrix Z = sampled_preview_loop(gains, rate_hz, c.delay_samples);
    c.spectral_radius = eigenvalues(Z).cwiseAbs().maxCoeff();
    if (!(c.spectral_radius < 1.0)) {
      throw DesignError("wheelbase preview: the sampled loop at " + std::to_string(v) + " m/s is not stable (spectral radius " +
                        std::to_string(c.spectral_radius) + ")");
    }
    checks.push_back(c);
  }
  return checks;
}

}  // namespace aftc
