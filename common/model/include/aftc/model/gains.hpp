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

/// A controller given in discrete time (a user's controller, aftc-design --controller-file):
///   xc[k+1] = Ad xc[k] + Bd y[k],  u[k] = Cd xc[k] + Dd y[k]  at rate_hz.
struct DiscreteController {
  double rate_hz = 0;  ///< 0: none (Controller I is continuous)
  Matrix Ad, Bd, Cd, Dd;
  bool given() const noexcept { return rate_hz > 0; }
};

/// Everything the plant, observer and controller cores take from a design.
struct LoopGains {
  VehicleConfig config;  ///< the vehicle (and design settings) the gains were made for
  /// Controller I of any order n: Ac n x n, Bc n x 4, Cc 2 x n, Dc 2 x 4 (the built-in designs:
  /// n = 12). For a discrete controller, its continuous equivalent (inverse ZOH, discretize.hpp).
  Controller K;
  /// Given (rate_hz > 0) when Controller I was given in discrete time: the cores run exactly
  /// these matrices, and only at their rate (sampled_gains.hpp).
  DiscreteController K_discrete;
  /// Anti-windup conditioning gain of Controller I (n x 2, anti_windup.hpp): the controller runs
  /// as xc' = Ac xc + Bc y + Lc (a - u) with a the force really applied. Empty: no conditioning.
  Matrix K_conditioning;
  Matrix L;              ///< observer gain 10x4 (augmented state of docs/MODEL.md)
  Matrix M;              ///< fault gain 2x2 (uC = -M f_hat) [N per fault unit]
  /// [i]: the controller for actuator i alone while the other one is stuck (12 states, inputs
  /// [y (4); the stuck force in fault units], output u_i [N]); Ac empty: none (Controller I's
  /// part on the healthy actuator stays).
  std::array<Controller, 2> single_actuator;
  /// They were designed for the comfort objective (the ISO plant's H2 synthesis); false: for
  /// the paper's weighting (gains files that do not say).
  bool single_actuator_comfort = false;
  bool has_single_actuator(int i) const { return single_actuator[i].Ac.rows() > 0; }
};

}  // namespace aftc
