// The gains the run-time cores need, as plain model types: Controller I as a state-space
// controller, the observer gain L and the fault gain M, with the vehicle they were made for.
// Produced by the design (aftc/design/design.hpp) or read from a gains file; the cores
// (aftc/runtime/*_core.hpp) depend on this header only, never on the syntheses.
#pragma once

#include <Eigen/Core>

#include <array>

#include "aftc/config/vehicle_config.hpp"
#include "aftc/model/state_space.hpp"

namespace aftc {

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

/// Everything the plant, observer and controller cores take from a design.
struct LoopGains {
  VehicleConfig config;  ///< the vehicle (and design settings) the gains were made for
  Controller K;          ///< Controller I: Ac 12x12, Bc 12x4, Cc 2x12, Dc 2x4
  Matrix L;              ///< observer gain 10x4 (augmented state of docs/MODEL.md)
  Matrix M;              ///< fault gain 2x2 (uC = -M f_hat) [N per fault unit]
  /// [i]: the controller for actuator i alone while the other one is stuck (12 states, inputs
  /// [y (4); the stuck force in fault units], output u_i [N]); Ac empty: none (Controller I's
  /// part on the healthy actuator stays).
  std::array<Controller, 2> single_actuator;
  bool has_single_actuator(int i) const { return single_actuator[i].Ac.rows() > 0; }
};

}  // namespace aftc
