// Controllers for one actuator alone, for the time the other one is stuck (fault isolation,
// aftc/runtime/fault_isolation.hpp): the same weighted H-infinity synthesis and verification as
// Controller I (controller_synthesis.hpp), on the paper's generalised plant with one control
// input and the stuck force as a known (measured) disturbance.
#pragma once

#include <array>

#include "aftc/config/vehicle_config.hpp"
#include "aftc/design/controller_synthesis.hpp"
#include "aftc/model/gains.hpp"
#include "aftc/model/halfcar_model.hpp"

namespace aftc {

/// The paper's generalised plant (build_paper_generalized_plant) for actuator `working` alone
/// (0 front, 1 rear), the other one, j, stuck:
///   inputs  [w_n (4) as the paper's; v (5): the paper's 4 noise channels and one more; u_working (1)]
///   outputs [z~ (5): the paper's without the Sz-scaled u_j row; y (5)]
/// where y_1..4 = C1 x + eps_reg v_1..4 as the paper's and the fifth measurement is the stuck
/// actuator's force in fault units, f~_j = Sw_f,j w_n,f,j, plus eps_reg v_5: the force u_j + M f~_j
/// of a stuck actuator enters the plant as the paper's fault f~_j on it (its command u_j is not
/// applied, so it is not a control input), and the isolation estimates it.
/// Preconditions as build_paper_generalized_plant. Throws std::invalid_argument for `working`
/// not 0 or 1, or inconsistent dimensions.
GeneralizedPlant build_single_actuator_plant(const HalfCarModel& model, const Matrix& M,
                                             const ControllerDesignConfig& cfg, int working);

/// min gamma s.t. F_l(P_i, K_i) is internally stable and ||F_l(P_i, K_i)||_inf < gamma for
/// P_i = build_single_actuator_plant(..., i), by the verified bisection of
/// synthesize_hinf_controller (same gamma_backoff and bisection_rel_tol). K_i has 12 states (14
/// behind an actuator lag), inputs [y (4); f~_j (fault units)] and one output, u_i [N].
/// Throws DesignError as synthesize_hinf_controller, std::invalid_argument as above.
HinfResult synthesize_single_actuator_controller(const HalfCarModel& model, const Matrix& M,
                                                 const ControllerDesignConfig& cfg, int working);

/// Re-verifies a stored single-actuator controller: dimensions (12 or 14 states as P_i, 5 inputs, 1 output),
/// F_l(P_i, K) stable and its AB13DD norm <= gamma (1e-9 relative), cross-checked by a
/// frequency sweep. Returns the verified norm. Throws DesignError naming what failed.
double verify_single_actuator_controller(const HalfCarModel& model, const Matrix& M,
                                         const ControllerDesignConfig& cfg, int working, const Controller& K,
                                         double gamma);

}  // namespace aftc
