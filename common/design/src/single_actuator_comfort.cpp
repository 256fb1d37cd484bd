// The comfort-objective controllers for one actuator alone (single_actuator.hpp): the ISO
// comfort plant of Controller I's comfort design with one control input and the stuck force as
// a measured input, by SB10HD (the comfort design's H2 synthesis).
#include <cmath>
#include <stdexcept>
#include <string>

#include "aftc/config/config_error.hpp"
#include "aftc/design/comfort_synthesis.hpp"
#include "aftc/design/single_actuator.hpp"

namespace aftc {

GeneralizedPlant build_iso_single_actuator_plant(const HalfCarModel& model, const Matrix& M,
                                                 const ControllerDesignConfig& cfg, int working) {
  if (working != 0 && working != 1) throw std::invalid_argument("single-actuator plant: actuator must be 0 or 1");
  if (M.rows() != kInputs || M.cols() != kFaults || !(std::abs(M(1 - working, 1 - working)) > 0)) {
    throw std::invalid_argument("single-actuator plant: M must be 2 x 2 with a non-zero diagonal");
  }
  IsoDesignConfig weights = cfg.iso;
  weights.pitch_arm_m *= cfg.single_actuator_pitch_weight;
  weights.force_ref_n = cfg.single_actuator_force_ref_n;
  const GeneralizedPlant iso = build_iso_generalized_plant(model, weights);
  const int stuck = 1 - working;
  // Every output but the stuck actuator's force penalty: its command is no control input.
  GeneralizedPlant gp = one_actuator_plant(iso, working, kIsoForceF + stuck);
  // The fifth measurement: the stuck force in fault units. The ISO plant's slow load on the stuck
  // actuator (state kStates + 2 + stuck, added to its force) stands for the force it holds.
  const Eigen::Index last = gp.P.outputs() - 1, noise = iso.disturbance_inputs + iso.noise_inputs;
  gp.P.C(last, kStates + 2 + stuck) = 1.0 / M(stuck, stuck);
  gp.P.D(last, noise) = cfg.eps_reg;
  gp.P.check_dimensions("single-actuator ISO generalized plant");
  return gp;
}

H2Result synthesize_iso_single_actuator_controller(const HalfCarModel& model, const Matrix& M,
                                                   const ControllerDesignConfig& cfg, int working) {
  try {
    return synthesize_h2_controller(build_iso_single_actuator_plant(model, M, cfg, working));
  } catch (const DesignError& e) {
    throw DesignError(std::string(working == 0 ? "front" : "rear") + "-only comfort controller: " + e.what());
  }
}

double verify_iso_single_actuator_controller(const HalfCarModel& model, const Matrix& M,
                                             const ControllerDesignConfig& cfg, int working, const Controller& K,
                                             double cost) {
  const std::string name = std::string(working == 0 ? "front" : "rear") + "-only comfort controller";
  const GeneralizedPlant gp = build_iso_single_actuator_plant(model, M, cfg, working);
  const StateSpace cl = stable_single_actuator_loop(gp, K, name);
  const double verified = h2_norm(cl);
  if (!(std::abs(verified - cost) <= 1e-6 * cost)) {
    throw DesignError("verification: " + name + " closed-loop H2 cost " + std::to_string(verified) +
                      " differs from its stored cost " + std::to_string(cost));
  }
  const double optimum = synthesize_h2_controller(gp).cost;
  if (!(verified <= optimum * (1 + 1e-6))) {
    throw DesignError("verification: " + name + " H2 cost " + std::to_string(verified) +
                      " is above the optimum " + std::to_string(optimum));
  }
  return verified;
}

}  // namespace aftc
