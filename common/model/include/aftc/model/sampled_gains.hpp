// The gains as the run-time cores use them: Controller I and the observer discretized exactly
// (zero-order hold, discretize.hpp) at the loop rate. The cores, the design report and the gains
// file's `sampled` section all take their matrices from here.
//
//   controller: xc_{k+1} = Ad xc_k + Bd y_k,   u_k = C xc_k + D y_k          (C = Cc, D = Dc)
//   observer:   s_{k+1}  = Ad s_k + Bd [u_k; y_k],   y_hat_k = C s_k (C = Ce, D = 0),
//               f_hat_k = the last two states of s_k [fault units]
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
/// output the predicted measurement Ce s. Throws std::invalid_argument for a bad rate.
DiscreteStateSpace sampled_observer(const LoopGains& gains, double rate_hz);

}  // namespace aftc
