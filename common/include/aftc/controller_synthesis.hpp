// Controller I: weighted H-infinity dynamic output feedback (paper eq. 21-24), synthesized with
// SLICOT SB10FD inside a gamma bisection whose acceptance test is the verified closed-loop norm.
#pragma once

#include "aftc/halfcar_model.hpp"
#include "aftc/hinf_norm.hpp"
#include "aftc/state_space.hpp"
#include "aftc/vehicle_config.hpp"

namespace aftc {

/// Generalised plant P for SB10FD, partitioned as
///   inputs  [w_n (4): Sw^-1-scaled (zrf, zrr, f~f, f~r);  v (4): fictitious sensor noise;  u (2)]
///   outputs [z~ (6) = Sz Wz z;  y (4) = C1 x + eps_reg v]
/// with states [x (8), W1 states (2), W2 states (2)]: 12 states.
///   W1 = (s^2 + 314.2 s + 987)/(s^2 + 43.98 s + 987)      on zs''
///   W2 = (s^2 + 50.27 s + 25.72)/(s^2 + 7.037 s + 25.72)  on phi''
struct GeneralizedPlant {
  StateSpace P;
  int disturbance_inputs = 4;  ///< w_n
  int noise_inputs = 4;        ///< v (regularisation)
  int control_inputs = 2;      ///< u
  int performance_outputs = 6; ///< z~
  int measurements = 4;        ///< y
};

/// Builds the paper's generalised plant with fault gain M (f~ enters through B M and D2 M).
GeneralizedPlant build_paper_generalized_plant(const HalfCarModel& model, const Matrix& M,
                                               const ControllerDesignConfig& cfg);

/// A dynamic output-feedback controller  xc' = Ac xc + Bc y,  u = Cc xc + Dc y  (positive
/// feedback convention, as in the paper's eq. 22).
struct Controller {
  Matrix Ac, Bc, Cc, Dc;
  /// All-zero controller of order n with ny inputs and nu outputs (output arrays for SLICOT).
  static Controller zeros(Eigen::Index n, Eigen::Index ny, Eigen::Index nu) {
    return Controller{Matrix::Zero(n, n), Matrix::Zero(n, ny), Matrix::Zero(nu, n), Matrix::Zero(nu, ny)};
  }
  StateSpace as_state_space() const { return StateSpace{Ac, Bc, Cc, Dc}; }
};

/// Lower LFT F_l(P, K) of the generalised plant with the controller (D22 = 0).
StateSpace close_loop(const GeneralizedPlant& gp, const Controller& K);

/// The generalised plant's performance map with u = 0 and without the noise input (K = 0, the
/// passive suspension): w_n -> z~.
StateSpace passive_loop(const GeneralizedPlant& gp);

struct HinfResult {
  Controller K;
  double gamma_opt = 0;   ///< smallest gamma accepted by the bisection (verified)
  double gamma = 0;       ///< gamma the central controller was computed at (backoff * gamma_opt)
  HinfNorm closed_loop;   ///< verified ||F_l(P,K)||_inf (AB13DD), all inputs incl. noise v
  double closed_loop_sweep = 0;        ///< same norm from the frequency sweep
  double closed_loop_no_noise = 0;     ///< ||w_n -> z~|| without the fictitious noise channel
  double passive_norm = 0;             ///< ||w_n -> z~|| with K = 0
  double closed_loop_spectral_abscissa = 0;  ///< max Re(eig(Acl)) < 0
  int sb10fd_calls = 0;
  double sb10fd_rcond[4] = {0, 0, 0, 0};  ///< RCOND of the final SB10FD call
};

/// Solves  min gamma  s.t. F_l(P, K) is internally stable and ||F_l(P,K)||_inf < gamma  for the
/// generalised plant of build_paper_generalized_plant (regularised by eps_reg), by bisection on
/// gamma. Each candidate comes from SB10FD (central controller); it is accepted only if the closed
/// loop is stable and its AB13DD norm <= gamma (SB10FD alone reports success below the optimum).
/// Then the central controller at gamma = cfg.gamma_backoff * gamma_opt is returned, verified.
/// Preconditions: cfg validated (eps_reg > 0, gamma_backoff > 1, 0 < bisection_rel_tol < 0.1).
/// Throws DesignError when no gamma is accepted or the final controller fails verification.
HinfResult synthesize_hinf_controller(const HalfCarModel& model, const Matrix& M,
                                      const ControllerDesignConfig& cfg);

/// The same verified bisection for any regular generalised plant `gp` (D21 full row rank, D12
/// full column rank), e.g. build_iso_generalized_plant; the paper's version calls it. Uses
/// cfg.gamma_backoff and cfg.bisection_rel_tol. Throws DesignError as above.
HinfResult synthesize_hinf_controller(const GeneralizedPlant& gp, const ControllerDesignConfig& cfg);

/// Central controller from SB10FD at a given gamma (no verification). Returns INFO (0 = success)
/// and fills K and rcond. Exposed for tests and for the bisection.
int sb10fd_central_controller(const GeneralizedPlant& gp, double gamma, Controller& K,
                              double rcond[4]);

}  // namespace aftc
