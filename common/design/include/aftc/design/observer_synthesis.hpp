// Observer (paper eq. 10-13, Theorem 1): the augmented robust H-infinity fault observer
//   s_hat' = Aef s_hat + Bef u + L (y - Ce s_hat),  f_hat = Cef s_hat
// with error dynamics  e' = (Aef - L Ce) e + (Fe~ - L De) w~,  f~ = Cef e,
// where w~ = [d (2), delta (2), v (4)], Fe~ = [Fe, 0] and De = [0, eps_obs I] (sensor noise
// channel that makes the problem well posed; see MODEL.md).
#pragma once

#include "aftc/model/halfcar_model.hpp"
#include "aftc/design/hinf_norm.hpp"
#include "aftc/config/vehicle_config.hpp"

namespace aftc {

struct ObserverResult {
  Matrix L;                 ///< 10x4 observer gain
  double beta = 0;          ///< required bound
  HinfNorm error_norm;      ///< verified ||T_f~w~||_inf (AB13DD)
  double error_norm_sweep = 0;   ///< same norm from the frequency sweep (from 1e-7 rad/s)
  double spectral_abscissa = 0;  ///< max Re(eig(Aef - L Ce)) < 0
  double fastest_pole_rad_s = 0; ///< max |eig(Aef - L Ce)|
  ObserverMethod method = ObserverMethod::Riccati;
};

/// Observer error system (Aef - L Ce, Fe~ - L De, Cef, 0) for a given L:
///   e' = (Aef - L Ce) e + [Fe, -eps_obs L] w~,  f~ = Cef e.
/// Preconditions: L is n x p (10 x 4) for aug's n states and p measurements (not checked).
/// Throws nothing.
StateSpace observer_error_system(const AugmentedFaultModel& aug, const Matrix& L, double eps_obs);

/// (a) Central H-infinity filter. Solves the filter Riccati equation
///   Aef Y + Y Aef' + Fe Fe' - Y (Ce'Ce/eps_obs^2 - Cef'Cef/beta^2) Y = 0,  Y >= 0 stabilising,
/// with SLICOT SB02MD (dual problem, SCAL='G' scaling), and sets L = Y Ce' / eps_obs^2.
/// Preconditions: beta and eps_obs finite and > 0 (else throws std::invalid_argument).
/// Throws DesignError if SB02MD fails (INFO != 0: typically beta too small for eps_obs), if Y is
/// not positive semidefinite (min eigenvalue < -1e-8 max(1, max eigenvalue): no filter for this
/// beta), or if the Riccati residual exceeds 1e-6 relative to ||Y G Y|| + ||Fe Fe'||.
Matrix riccati_observer_gain(const AugmentedFaultModel& aug, double beta, double eps_obs);

/// (b) Theorem 1's LMI with a gain-bounding objective, solved with DSDP:
///   min trace(P1) + w trace(Z)  s.t.  P1 > 0,
///   [[Aef'P1 + P1 Aef - Ce'Y1' - Y1 Ce,  P1 Fe~ - Y1 De,  Cef'], [*, -beta^2 I, 0], [*, *, -I]] < 0,
///   [[Z, Y1'], [Y1, P1]] >= 0,   L = P1^-1 Y1
/// (strict inequalities with margins 1e-6; Fe~ = [Fe, 0], De = [0, eps_obs I], w = gain_weight).
/// Preconditions: beta, eps_obs and gain_weight finite and > 0 (eps_obs > 0 as the config
/// requires: without the noise channel the problem is ill-posed); aug of the half-car (10
/// states, 4 measurements, Fe 10 x 4, Cef 2 x 10). Throws std::invalid_argument otherwise.
/// Throws DesignError if a DSDP call fails, DSDP does not converge or ends infeasible (solution
/// type not primal-dual feasible, infeasibility r != 0), or the returned point is not finite,
/// has P1 not positive definite, violates the LMI (checked with Eigen) or gives a non-finite L.
Matrix lmi_observer_gain(const AugmentedFaultModel& aug, double beta, double eps_obs,
                         double gain_weight);

/// Designs L by the configured method and verifies it: error system stable and its AB13DD norm
/// (cross-checked by a sweep, within 0.1 %) < beta. Preconditions: cfg as validate() requires
/// (beta, eps_obs, lmi_gain_weight > 0). Throws what the gain function throws, and DesignError if
/// L is not finite or verification fails.
ObserverResult synthesize_observer(const AugmentedFaultModel& aug, const ObserverDesignConfig& cfg);

}  // namespace aftc
