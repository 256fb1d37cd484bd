#include "aftc/design/single_actuator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "aftc/config/config_error.hpp"
#include "aftc/design/hinf_norm.hpp"

namespace aftc {

GeneralizedPlant one_actuator_plant(const GeneralizedPlant& full, int working, int dropped_row) {
  if (working != 0 && working != 1) throw std::invalid_argument("single-actuator plant: actuator must be 0 or 1");
  const int nw = full.disturbance_inputs, nv = full.noise_inputs, nz = full.performance_outputs;
  const int ny = full.measurements;
  if (dropped_row < 0 || dropped_row >= nz || full.control_inputs != kInputs) {
    throw std::invalid_argument("single-actuator plant: the dropped row must be a performance output of a two-input plant");
  }
  const StateSpace& P = full.P;
  const Eigen::Index n = P.states();
  GeneralizedPlant gp;
  gp.disturbance_inputs = nw;
  gp.noise_inputs = nv + 1;
  gp.control_inputs = 1;
  gp.performance_outputs = nz - 1;
  gp.measurements = ny + 1;
  const int m = gp.disturbance_inputs + gp.noise_inputs + gp.control_inputs;
  const int p = gp.performance_outputs + gp.measurements;
  gp.P.A = P.A;
  gp.P.B = Matrix::Zero(n, m);
  gp.P.B.leftCols(nw + nv) = P.B.leftCols(nw + nv);
  gp.P.B.col(m - 1) = P.B.col(nw + nv + working);
  gp.P.C = Matrix::Zero(p, n);
  gp.P.D = Matrix::Zero(p, m);
  int row = 0;
  for (int r = 0; r < nz + ny; ++r) {
    if (r == dropped_row) continue;
    gp.P.C.row(row) = P.C.row(r);
    gp.P.D.block(row, 0, 1, nw + nv) = P.D.block(r, 0, 1, nw + nv);
    gp.P.D(row, m - 1) = P.D(r, nw + nv + working);
    ++row;
  }
  return gp;
}

GeneralizedPlant build_single_actuator_plant(const HalfCarModel& model, const Matrix& M,
                                             const ControllerDesignConfig& cfg, int working) {
  const GeneralizedPlant paper = build_paper_generalized_plant(model, M, cfg);
  const int stuck = 1 - working;
  // Every performance output but the stuck actuator's command (u_f, u_r are the last two).
  GeneralizedPlant gp = one_actuator_plant(paper, working, paper.performance_outputs - 2 + stuck);
  // The fifth measurement: the stuck force in fault units, f~_j = Sw_f,j w_n,2+j, plus noise.
  const Eigen::Index last = gp.P.outputs() - 1, noise = paper.disturbance_inputs + paper.noise_inputs;
  gp.P.D(last, 2 + stuck) = cfg.Sw[2 + stuck];
  gp.P.D(last, noise) = cfg.eps_reg;
  gp.P.check_dimensions("single-actuator generalized plant");
  return gp;
}

HinfResult synthesize_single_actuator_controller(const HalfCarModel& model, const Matrix& M,
                                                 const ControllerDesignConfig& cfg, int working) {
  try {
    return synthesize_hinf_controller(build_single_actuator_plant(model, M, cfg, working), cfg);
  } catch (const DesignError& e) {
    throw DesignError(std::string(working == 0 ? "front" : "rear") + "-only controller: " + e.what());
  }
}

StateSpace stable_single_actuator_loop(const GeneralizedPlant& gp, const Controller& K, const std::string& name) {
  const Eigen::Index n = gp.P.states();
  if (K.Ac.rows() != n || K.Ac.cols() != n || K.Bc.rows() != n || K.Bc.cols() != gp.measurements ||
      K.Cc.rows() != 1 || K.Cc.cols() != n || K.Dc.rows() != 1 || K.Dc.cols() != gp.measurements) {
    throw DesignError("verification: " + name + " must have " + std::to_string(n) + " states, " +
                      std::to_string(gp.measurements) + " inputs and 1 output");
  }
  const StateSpace cl = close_loop(gp, K);
  const double abscissa = spectral_abscissa(cl.A);
  if (!(abscissa < 0)) {
    throw DesignError("verification: " + name + " closed loop is unstable (max Re(eig) = " +
                      std::to_string(abscissa) + ")");
  }
  return cl;
}

double verify_single_actuator_controller(const HalfCarModel& model, const Matrix& M,
                                         const ControllerDesignConfig& cfg, int working, const Controller& K,
                                         double gamma) {
  const std::string name = std::string(working == 0 ? "front" : "rear") + "-only controller";
  const StateSpace cl = stable_single_actuator_loop(build_single_actuator_plant(model, M, cfg, working), K, name);
  const double norm = hinf_norm_ab13dd(cl).norm;
  if (!(norm <= gamma * (1 + 1e-9))) {
    throw DesignError("verification: " + name + " closed-loop norm " + std::to_string(norm) +
                      " exceeds its bound gamma = " + std::to_string(gamma));
  }
  const double sweep = hinf_norm_sweep(cl, 1e-3, 1e5).norm;
  if (std::abs(sweep - norm) > 1e-4 * norm) {
    throw DesignError("verification: AB13DD (" + std::to_string(norm) + ") and frequency sweep (" +
                      std::to_string(sweep) + ") disagree on the " + name + " norm");
  }
  return norm;
}

}  // namespace aftc
