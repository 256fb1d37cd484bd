// The gains as the run-time cores use them: Controller I and the observer discretized exactly
// (zero-order hold, discretize.hpp) at the loop rate. The cores, the design report and the gains
// file's `sampled` section all take their matrices from here.
//
//   controller: xc_{k+1} = Ad xc_k + Bd y_k,   u_k = C xc_k + D y_k          (C = Cc, D = Dc)
//   observer:   s_{k+1}  = Ad s_k + Bd [u_k; y_k],   y_hat_k = C s_k (C = Ce, D = 0),
//               f_hat_k = states 8, 9 of s_k [fault units] (with an actuator lag, states 10, 11
//               are the modelled actuator forces [N])
#pragma once

#include "aftc/model/discretize.hpp"
#include "aftc/model/gains.hpp"

namespace aftc {

/// Controller I sampled at rate_hz. Throws std::invalid_argument for a rate that is not
/// finite and > 0.
DiscreteStateSpace sampled_controller(const Controller& K, double rate_hz);

/// Controller I of `gains` as it runs at rate_hz: the ZOH of K, or, for a controller given in
/// discrete time, its own matrices. Throws std::invalid_argument for a bad rate, or a rate other
/// than a discrete controller's (its message names both rates).
DiscreteStateSpace sampled_controller(const LoopGains& gains, double rate_hz);

/// The observer of `gains` (L, M and the vehicle) sampled at rate_hz: inputs [uf, ur, y (4)],
/// output the predicted measurement Ce s. With an actuator lag (config.actuator) the observer
/// runs behind the actuator's model: 12 states [s (10); F_hat (2)], C = [Ce, 0]
/// (observer_state_space_with_actuator). Throws std::invalid_argument for a bad rate.
DiscreteStateSpace sampled_observer(const LoopGains& gains, double rate_hz);


/// The wheelbase preview of `gains` (LoopGains::preview) sampled at rate_hz:
///   estimator  xe[k+1] = estimator.Ad xe[k] + estimator.Bd [force[k]; y[k]] (ZOH),
///              predicted y = estimator.C xe, road heights [front; rear] = road_output xe [m];
///   taps       u_p[k] = sum_j taps.col(j) zrr'[k + j], j = 0 .. horizon_s rate_hz: the exact
///              preview integral of a rear road velocity held over each sample,
///              taps.col(j) = kernel_out Phi^j int_0^T exp(kernel_A s) ds kernel_in, Phi = exp(kernel_A T);
///   known      Controller I's state xc[k+1] += known [u_p[k]; zrr'[k]]: the ZOH of known_input
///              through Controller I's Ac.
struct SampledPreview {
  DiscreteStateSpace estimator;
  Matrix road_output;  // 2 x ne: front, rear road height
  Matrix taps;         // 2 x (horizon samples + 1)
  Matrix known;        // n x 3
};
/// Throws std::invalid_argument for a bad rate or gains without a preview.
SampledPreview sampled_preview(const LoopGains& gains, double rate_hz);
/// The delay line's length N at speed v [m/s]: round(((a + b) / v - estimator_delay_s) rate_hz),
/// the samples between the front estimate and the rear wheel meeting that road. 0 for v <= 0.
int preview_delay_samples(const PreviewGains& preview, double speed_m_s, double rate_hz) noexcept;

}  // namespace aftc
