// Observer (paper eq. 10-13, Theorem 1): the augmented robust H-infinity fault observer
//   s_hat' = Aef s_hat + Bef u + L (y - Ce s_hat),  f_hat = Cef s_hat
// with error dynamics  e' = (Aef - L Ce) e + (Fe~ - L De) w~,  f~ = Cef e,
// where w~ = [d (2), delta (2), v (4)], Fe~ = [Fe, 0] and De = [0, eps_obs I] (sensor noise
// channel that makes the problem well posed; see MODEL.md).
#pragma once

#include "aftc/halfcar_model.hpp"
#include "aftc/hinf_norm.hpp"
#include "aftc/vehicle_config.hpp"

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

/// Observer error system (Aef - L Ce, Fe~ - L De, Cef, 0) for a given L.
StateSpace observer_error_system(const AugmentedFaultModel& aug, const Matrix& L, double eps_obs);

/// The observer itself as a system with inputs [u (2); y (4)] and output s_hat (10):
///   s_hat' = (Aef - L Ce) s_hat + [Bef, L] [u; y].
StateSpace observer_state_space(const AugmentedFaultModel& aug, const Matrix& L);

/// (a) Central H-infinity filter. Solves the filter Riccati equation
///   Aef Y + Y Aef' + Fe Fe' - Y (Ce'Ce/eps_obs^2 - Cef'Cef/beta^2) Y = 0,  Y >= 0 stabilising,
/// with SLICOT SB02MD (dual problem, SCAL='G' scaling), and sets L = Y Ce' / eps_obs^2.
/// Preconditions: beta > 0, eps_obs > 0. Throws DesignError if SB02MD fails or Y is not PSD.
Matrix riccati_observer_gain(const AugmentedFaultModel& aug, double beta, double eps_obs);

/// (b) Theorem 1's LMI with a gain-bounding objective, solved with DSDP:
///   min trace(P1) + w trace(Z)  s.t.  P1 > 0,
///   [[Aef'P1 + P1 Aef - Ce'Y1' - Y1 Ce,  P1 Fe~ - Y1 De,  Cef'], [*, -beta^2 I, 0], [*, *, -I]] < 0,
///   [[Z, Y1'], [Y1, P1]] >= 0,   L = P1^-1 Y1.
/// Throws DesignError if DSDP fails or the returned point violates the LMI.
Matrix lmi_observer_gain(const AugmentedFaultModel& aug, double beta, double eps_obs,
                         double gain_weight);

/// Designs L by the configured method and verifies it: error system stable and its AB13DD norm
/// (cross-checked by a sweep) < beta. Throws DesignError if verification fails.
ObserverResult synthesize_observer(const AugmentedFaultModel& aug, const ObserverDesignConfig& cfg);

}  // namespace aftc
