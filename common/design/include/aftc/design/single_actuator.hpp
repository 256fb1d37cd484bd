// Controllers for one actuator alone, for the time the other one is stuck (fault isolation,
// aftc/runtime/fault_isolation.hpp), with the stuck force as a known (measured) input: for the
// comfort objective (the ISO plant and H2 synthesis of comfort_synthesis.hpp, what aftc-design
// stores), or the paper's weighted H-infinity synthesis and verification of Controller I
// (controller_synthesis.hpp).
#pragma once

#include <array>
#include <string>

#include "aftc/config/vehicle_config.hpp"
#include "aftc/design/comfort_synthesis.hpp"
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

/// A two-input generalised plant reduced to actuator `working` (0 front, 1 rear): its control
/// column, every output but the performance output `dropped_row` (the other actuator's force
/// penalty), one more noise input (last of v) and one more measurement row (last, zero: the
/// caller makes it the stuck force). Throws std::invalid_argument for `working` not 0 or 1, a
/// row that is no performance output, or a plant without two control inputs.
GeneralizedPlant one_actuator_plant(const GeneralizedPlant& full, int working, int dropped_row);

/// The closed loop F_l(gp, K) of a single-actuator controller, checked: K of gp's states, gp's
/// measurements as inputs and one output, and the loop stable. Throws DesignError naming `name`
/// and what failed.
StateSpace stable_single_actuator_loop(const GeneralizedPlant& gp, const Controller& K, const std::string& name);

/// The ISO comfort plant (build_iso_generalized_plant with cfg.iso, its pitch_arm_m times
/// cfg.single_actuator_pitch_weight and its force_ref_n cfg.single_actuator_force_ref_n, behind
/// the model's actuator lag) for actuator `working` alone (0 front, 1 rear), the other one, j, stuck:
///   inputs  [w (5) as the ISO plant's; v (5): its 4 sensor noises and one more; u_working (1)]
///   outputs [z (7): the ISO plant's without the force penalty of u_j; y (5)]
/// where y_1..4 are the ISO plant's and the fifth measurement is the stuck force in fault units,
/// x_l,j / M_jj + eps_reg v_5: the ISO plant's slow load on actuator j, a force added to it,
/// stands for the force the stuck actuator holds (its command is not applied, so it is no
/// control input), which the isolation estimates. 12 states (14 behind a lag).
/// Throws std::invalid_argument for `working` not 0 or 1 or M not 2 x 2 with M_jj != 0, and what
/// build_iso_generalized_plant throws.
GeneralizedPlant build_iso_single_actuator_plant(const HalfCarModel& model, const Matrix& M,
                                                 const ControllerDesignConfig& cfg, int working);

/// The H2-optimal controller of build_iso_single_actuator_plant (synthesize_h2_controller,
/// SB10HD): min ||F_l(P_i, K_i)||_2 over stabilising K_i; inputs [y (4); f~_j (fault units)], one
/// output u_i [N]. Throws DesignError (naming the actuator) as synthesize_h2_controller.
H2Result synthesize_iso_single_actuator_controller(const HalfCarModel& model, const Matrix& M,
                                                   const ControllerDesignConfig& cfg, int working);

/// Re-verifies a stored comfort single-actuator controller: dimensions, F_l(P_i, K) stable, its
/// H2 cost equal to `cost` (1e-6 relative) and not above the optimum recomputed by SB10HD.
/// Returns the verified cost. Throws DesignError naming what failed.
double verify_iso_single_actuator_controller(const HalfCarModel& model, const Matrix& M,
                                             const ControllerDesignConfig& cfg, int working, const Controller& K,
                                             double cost);

}  // namespace aftc
