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

/// Wheelbase preview (beyond the paper; aftc/design/wheelbase_preview.hpp): the front road
/// estimated from y and the applied force, delayed by the wheelbase at the vehicle's speed, and
/// fed forward to Controller I as the rear wheel's known road. Continuous-time matrices; the
/// controller core samples them at its rate (aftc/runtime/wheelbase_preview.hpp).
///   estimator:  xe' = estimator_A xe + estimator_B [force (2) N; y (4)],
///               predicted y = estimator_C xe,  road heights [zrf; zrr] = road_output xe [m]
///   preview:    u_p(t) = int_0^h kernel_out exp(kernel_A s) kernel_in zrr'(t + s) ds  [N]
///   Controller I's state is told what the preview adds: xc' += known_input [u_p; zrr'(t)]
struct PreviewGains {
  Matrix estimator_A, estimator_B, estimator_C, road_output;
  Matrix kernel_A, kernel_in, kernel_out, known_input;
  double horizon_s = 0;      ///< the longest preview used, h [s]
  /// The estimate is about estimator_gain x the front road estimator_delay_s ago (the least-squares
  /// fit of its response over 0.5-10 Hz): the delay line is read that much later and divided by it.
  double estimator_delay_s = 0;
  double estimator_gain = 1;
  double wheelbase_m = 0;    ///< a + b: the rear wheel meets the front's road (a + b)/v later
  bool given() const noexcept { return estimator_A.rows() > 0; }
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
  /// The wheelbase preview (empty unless the design asked for it: design.preview).
  PreviewGains preview;
};

}  // namespace aftc
