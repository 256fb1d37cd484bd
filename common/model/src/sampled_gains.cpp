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

}  // namespace aftc
