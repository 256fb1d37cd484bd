// Anti-windup by conditioning (Kothare, Campo, Morari & Nett, Automatica 30(12), 1994; the
// observer form of Åström and Rundqwist): Controller I is run as
//   xc' = Ac xc + Bc y + Lc (a - u),   u = Cc xc + Dc y
// where a is the force the actuator really applies as far as the controller knows it; aftc's
// controller core gives it the command as limited to the actuator's force and rate limits. While
// a = u it is Controller I unchanged; otherwise its state follows the force applied instead of
// integrating what the limit took away. Controller II's command is u + uC: a - u is then the part
// of the limit's cut that Controller I's own command causes (controller_i_deficit in
// controller_core.hpp), so that a compensation the actuator cannot give (Controller II pushing a
// stuck actuator to its limit before the isolation) does not move Controller I's state.
#pragma once

#include "aftc/model/gains.hpp"

namespace aftc {

struct AntiWindupGain {
  Matrix Lc;                     ///< n x 2 conditioning gain [state units per N]
  double fastest_pole_rad_s = 0; ///< max |eig(Ac - Lc Cc)|
  double spectral_abscissa = 0;  ///< max Re eig(Ac - Lc Cc) (< 0)
  double rho = 0;                ///< the weight R = rho^2 I that was chosen
};

/// The conditioning gain Lc = X Cc' / rho^2 of the filter Riccati equation (SLICOT SB02MD, the
/// dual problem)
///   Ac X + X Ac' + I - X Cc' Cc X / rho^2 = 0,
/// so that Ac - Lc Cc is Hurwitz. rho is the smallest (strongest conditioning) on a log grid
/// 1e-6..1e6 for which the fastest pole of Ac - Lc Cc is at most max(max_speed_rad_s, the
/// fastest pole of Ac): the conditioned controller stays as fast as the loop rate allows (500
/// rad/s: 0.5 rad per sample at 1 kHz). A cap at Ac's own fastest pole leaves a controller whose
/// fastest pole any conditioning raises a little unconditioned (the comfort design behind a lag).
/// Preconditions: K of order n >= 1 with 2 outputs; (Ac, Cc) detectable.
/// @throws DesignError if no rho gives a stable conditioned controller (SB02MD fails throughout).
/// @throws std::invalid_argument for an empty controller or max_speed_rad_s <= 0.
AntiWindupGain design_anti_windup(const Controller& K, double max_speed_rad_s = 500.0);

}  // namespace aftc
