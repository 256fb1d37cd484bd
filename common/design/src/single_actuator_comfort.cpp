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
  const int nd = iso.disturbance_inputs, nv = iso.noise_inputs, nz = iso.performance_outputs;
  const int ny = iso.measurements;
  const StateSpace& P = iso.P;
  const Eigen::Index n = P.states();
  GeneralizedPlant gp;
  gp.disturbance_inputs = nd;
  gp.noise_inputs = nv + 1;
  gp.control_inputs = 1;
  gp.performance_outputs = nz - 1;
  gp.measurements = ny + 1;
  const int m = gp.disturbance_inputs + gp.noise_inputs + gp.control_inputs;
  gp.P.A = P.A;
  gp.P.B = Matrix::Zero(n, m);
  gp.P.B.leftCols(nd + nv) = P.B.leftCols(nd + nv);
  gp.P.B.col(m - 1) = P.B.col(nd + nv + working);
  gp.P.C = Matrix::Zero(gp.performance_outputs + gp.measurements, n);
  gp.P.D = Matrix::Zero(gp.performance_outputs + gp.measurements, m);
  int row = 0;
  for (int r = 0; r < nz + ny; ++r) {
    if (r == kIsoForceF + stuck) continue;  // the stuck actuator's command is no control input
    gp.P.C.row(row) = P.C.row(r);
    gp.P.D.block(row, 0, 1, nd + nv) = P.D.block(r, 0, 1, nd + nv);
    gp.P.D(row, m - 1) = P.D(r, nd + nv + working);
    ++row;
  }
  // The fifth measurement: the stuck force in fault units. The ISO plant's slow load on the stuck
  // actuator (state kStates + 2 + stuck, added to its force) stands for the force it holds.
  gp.P.C(row, kStates + 2 + stuck) = 1.0 / M(stuck, stuck);
  gp.P.D(row, nd + nv) = cfg.eps_reg;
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
