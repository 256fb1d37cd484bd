#include "aftc/model/sampled_gains.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "aftc/model/halfcar_model.hpp"

namespace aftc {

namespace {
double sample_time(double rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("sampled gains: rate must be finite and > 0 Hz");
  return 1.0 / rate_hz;
}
}  // namespace

DiscreteStateSpace sampled_controller(const Controller& K, double rate_hz) {
  return discretize_zoh(K.as_state_space(), sample_time(rate_hz));
}

DiscreteStateSpace sampled_controller(const LoopGains& gains, double rate_hz) {
  if (!gains.K_discrete.given()) return sampled_controller(gains.K, rate_hz);
  const DiscreteController& k = gains.K_discrete;
  const double T = sample_time(rate_hz);
  if (rate_hz != k.rate_hz) {
    std::ostringstream m;
    m.precision(12);
    m << "Controller I is discrete at " << k.rate_hz << " Hz and cannot run at " << rate_hz << " Hz";
    throw std::invalid_argument(m.str());
  }
  return DiscreteStateSpace{k.Ad, k.Bd, k.Cd, k.Dd, T};
}

DiscreteStateSpace sampled_observer(const LoopGains& gains, double rate_hz) {
  const double T = sample_time(rate_hz);
  const AugmentedFaultModel aug = build_augmented_fault_model(build_halfcar_model(gains.config.vehicle), gains.M);
  DiscreteStateSpace d =
      discretize_zoh(observer_state_space_with_actuator(aug, gains.L, gains.config.actuator.time_constant_s), T);
  d.C = Matrix::Zero(aug.Ce.rows(), d.Ad.rows());
  d.C.leftCols(aug.Ce.cols()) = aug.Ce;
  d.D = Matrix::Zero(aug.Ce.rows(), d.Bd.cols());
  return d;
}

int preview_delay_samples(const PreviewGains& p, double speed_m_s, double rate_hz) noexcept {
  if (!(speed_m_s > 0) || !std::isfinite(speed_m_s)) return 0;
  return std::max(0, static_cast<int>(std::lround((p.wheelbase_m / speed_m_s - p.estimator_delay_s) * rate_hz)));
}

SampledPreview sampled_preview(const LoopGains& gains, double rate_hz) {
  const double T = sample_time(rate_hz);
  const PreviewGains& p = gains.preview;
  if (!p.given()) throw std::invalid_argument("sampled preview: the gains have no wheelbase preview");
  SampledPreview s;
  s.estimator = discretize_zoh(StateSpace{p.estimator_A, p.estimator_B, p.estimator_C,
                                          Matrix::Zero(p.estimator_C.rows(), p.estimator_B.cols())}, T);
  s.road_output = p.road_output;
  const DiscreteStateSpace kernel = discretize_zoh(
      StateSpace{p.kernel_A, p.kernel_in, p.kernel_out, Matrix::Zero(p.kernel_out.rows(), 1)}, T);
  const long taps = std::lround(p.horizon_s * rate_hz) + 1;
  s.taps = Matrix(p.kernel_out.rows(), taps);
  Matrix w = kernel.Bd;  // Phi^j W
  for (long j = 0; j < taps; ++j) {
    s.taps.col(j) = p.kernel_out * w;
    w = kernel.Ad * w;
  }
  s.known = discretize_zoh(StateSpace{gains.K.Ac, p.known_input, Matrix::Zero(1, gains.K.Ac.rows()),
                                      Matrix::Zero(1, p.known_input.cols())}, T).Bd;
  return s;
}

}  // namespace aftc
