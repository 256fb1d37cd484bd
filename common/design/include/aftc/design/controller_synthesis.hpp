// Controller I: weighted H-infinity dynamic output feedback (paper eq. 21-24), synthesized with
// SLICOT SB10FD inside a gamma bisection that accepts a gamma only if the verified closed-loop norm is below it.
#pragma once

#include "aftc/model/halfcar_model.hpp"
#include "aftc/design/hinf_norm.hpp"
#include "aftc/model/gains.hpp"
#include "aftc/model/state_space.hpp"
#include "aftc/config/vehicle_config.hpp"

namespace aftc {

/// Generalised plant P for SB10FD, partitioned as
///   inputs  [w_n (4): Sw^-1-scaled (zrf, zrr, f~f, f~r);  v (4): fictitious sensor noise;  u (2)]
///   outputs [z~ (6) = Sz Wz z;  y (4) = C1 x + eps_reg v]
/// with states [x (8), W1 states (2), W2 states (2)]: 12 states; with model.actuator_time_constant_s
/// > 0 the plant is taken behind that lag (with_actuator_lag): 14 states, u the commanded force.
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

/// Builds the paper's generalised plant with fault gain M (f~ enters through B M and D2 M):
///   x' = A x + [Bd Sw_d, B M Sw_f] w_n + B u,   weights W1, W2 on zs'', phi'',
///   z~ = Sz [W1 zs''; W2 phi''; defl_f; defl_r; u] (z = C2 x + D2 (u + M Sw_f w_f)),
///   y = C1 x + eps_reg v.
/// Preconditions: model from build_halfcar_model (8 states), M kInputs x kFaults, cfg as
/// validate() requires (Sz, Sw > 0, eps_reg in (0, 1)); not checked here. Throws
/// std::invalid_argument only if the assembled dimensions are inconsistent
/// (StateSpace::check_dimensions).
GeneralizedPlant build_paper_generalized_plant(const HalfCarModel& model, const Matrix& M,
                                               const ControllerDesignConfig& cfg);

/// gp behind a first-order lag on each control input (the actuator the design assumes):
///   F' = (u - F)/tau, appended as states after gp's; every output that gp fed from u is fed from
///   F, except the performance rows independent of gp's state (C row zero: the force penalties,
///   u or u plus an input disturbance), which keep weighting the command u, so D12 keeps its rank.
/// tau_s <= 0 returns gp unchanged. Preconditions: D22 = 0 (not checked). Throws nothing.
GeneralizedPlant with_actuator_lag(const GeneralizedPlant& gp, double tau_s);

/// Lower LFT F_l(P, K) of the generalised plant with the controller (positive feedback u = K y,
/// D22 = 0), inputs [w_n, v], outputs z~:
///   A_cl = [[A + B2 Dc C2, B2 Cc], [Bc C2, Ac]],  B_cl = [B1 + B2 Dc D21; Bc D21],
///   C_cl = [C1 + D12 Dc C2, D12 Cc],  D_cl = D11 + D12 Dc D21.
/// Preconditions: D22 = 0 (both generalised plants here); K has gp.measurements inputs and
/// gp.control_inputs outputs (not checked). Throws nothing; stability is not checked.
StateSpace close_loop(const GeneralizedPlant& gp, const Controller& K);

/// The generalised plant's performance map with u = 0 and without the noise input (K = 0, the
/// passive suspension): w_n -> z~, i.e. (A, B1 restricted to w_n, C1, D11 restricted to w_n).
/// Preconditions: gp's partition sizes match gp.P. Throws nothing.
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
/// The bisection stops when (hi - lo) <= bisection_rel_tol * hi and returns gamma_opt = hi.
/// Preconditions: M is kInputs x kFaults; cfg as validate() (vehicle_config.cpp) requires, not
/// re-checked here: Sz, Sw > 0, eps_reg in (0, 1), gamma_backoff in (1, 10],
/// bisection_rel_tol in [1e-12, 1e-2].
/// Throws DesignError when no gamma up to 1e8 is accepted, when the central controller at
/// gamma_backoff * gamma_opt fails verification, or when AB13DD fails on the final loop;
/// std::invalid_argument as build_paper_generalized_plant.
HinfResult synthesize_hinf_controller(const HalfCarModel& model, const Matrix& M,
                                      const ControllerDesignConfig& cfg);

/// The same verified bisection for any regular generalised plant `gp` (D21 full row rank, D12
/// full column rank), e.g. build_iso_generalized_plant; the paper's version calls it. Uses only
/// cfg.gamma_backoff (in (1, 10]) and cfg.bisection_rel_tol (in [1e-12, 1e-2]), not re-checked.
/// Throws DesignError as above.
HinfResult synthesize_hinf_controller(const GeneralizedPlant& gp, const ControllerDesignConfig& cfg);

/// Central controller from SB10FD at a given gamma (no verification): solves the X and Y
/// H-infinity Riccati equations of the gamma-suboptimal output-feedback problem for gp (Glover-
/// Doyle) and forms the central K (order = gp's states). Returns INFO (0 = success; > 0 when gamma
/// is too small or an SB10FD assumption fails) and fills K and rcond. Exposed for tests and for
/// the bisection.
/// Preconditions: gamma > 0; gp meets SB10FD's assumptions ((A, B2) stabilisable, (C2, A)
/// detectable, D12 full column rank, D21 full row rank, no imaginary-axis zeros of the
/// P12/P21 blocks), otherwise INFO reports it. Throws nothing (failures are in INFO).
int sb10fd_central_controller(const GeneralizedPlant& gp, double gamma, Controller& K,
                              double rcond[4]);

}  // namespace aftc
