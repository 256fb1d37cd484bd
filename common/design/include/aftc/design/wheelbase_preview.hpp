// Beyond the paper: wheelbase preview. The rear wheel meets the front wheel's road (a + b)/v
// later; aftc estimates the front road from the sensors it has (no preview sensor) and feeds it
// forward to the rear as a known disturbance.
//
// Front road estimator: a Kalman filter on the half-car in deflection coordinates
// (build_relative_model) with each wheel's road velocity a state, white noise of the design
// road (ISO 8608 at iso.road_speed_m_s) through a first-order low pass at road_corner_hz:
//   xe = [xr (8); zrf'; zrr'; (F (2): the actuator lag's forces)],
//   xe' = Ae xe + Bf force + Ge w,   y = Ce xe + v,   E[w w'] = I, E[v v'] = diag(n_i^2 / 2),
// n_i the design's one-sided sensor noise densities; its gain Le = P Ce' V^-1 with
//   Ae P + P Ae' - P Ce' V^-1 Ce P + Ge Ge' = 0   (SLICOT SB02MD).
// The force input is the force applied (the command plus M f_hat: the observer's fault), so the
// estimation error does not depend on the loop.
//
// Preview law: the LQ preview of the ISO plant (Tomizuka's certainty equivalence). For the cost
// of the comfort design, int |C1 x + D12 u|^2 dt, with the rear road velocity d_r known over
// [t, t + h], the optimum is u = F x + u_p,
//   F = -R^-1 (B2' X + D12' C1),  R = D12' D12,  X the control Riccati solution of the ISO plant,
//   u_p(t) = -R^-1 B2' int_0^h exp(Acl' s) X Gr d_r(t + s) ds,  Acl = A + B2 F,
// Gr the ISO plant's rear road column. Controller I of the comfort design (SB10HD) is this
// plant's observer-based H2 controller (Cc = F, its state the estimate of x: checked), so the
// preview adds u_p to its output and tells its state equation u_p and d_r.
#pragma once

#include <array>
#include <vector>

#include "aftc/design/controller_synthesis.hpp"
#include "aftc/model/gains.hpp"

namespace aftc {

/// Designs the wheelbase preview of the comfort Controller I `K` for `config` (design.preview,
/// design.controller.iso, the vehicle's wheelbase and actuator lag).
/// Preconditions: config validated (design.controller.method iso_h2); K synthesized by
/// synthesize_h2_controller on build_iso_generalized_plant(model, config.design.controller.iso).
/// Throws DesignError if a Riccati equation has no stabilising solution (SB02MD), if K's output
/// matrix is not the LQ gain F of the ISO plant (relative difference above 1e-6: K is not the
/// observer-based H2 controller the preview extends), or if the estimator is not stable.
PreviewGains design_wheelbase_preview(const HalfCarModel& model, const VehicleConfig& config, const Controller& K);

/// The design's H2 cost with the rear road known over the horizon (perfect preview: the road
/// estimate exact), from the cost without preview h2_cost (close_loop of gp and Controller I):
///   J_p^2 = J^2 - int_0^h |R^(1/2) kernel(s) b_r|^2 ds,  kernel(s) = kernel_out exp(kernel_A s) kernel_in,
/// b_r the ISO plant's rear road column (sqrt of the design road's intensity), by the trapezoid
/// rule on 1 ms. Preconditions: preview from design_wheelbase_preview for gp. Throws DesignError if
/// the reduction exceeds the rear road's part of J^2 (inconsistent gains).
double perfect_preview_h2_cost(const GeneralizedPlant& gp, const PreviewGains& preview, double h2_cost);

/// The preview's verified figures at one speed, for the loop sampled at rate_hz (ZOH plant,
/// controller, estimator and the delay line of round((a + b) / (v T)) samples).
struct PreviewLoopCheck {
  double speed_m_s = 0;
  int delay_samples = 0;
  double spectral_radius = 0;  ///< of the whole sampled loop (< 1: stable)
};
/// Checks the sampled loop of the physical plant (8 states and the actuator lag's 2), Controller I with
/// its preview, the estimator and the delay line, at each speed: its spectral radius (eigenvalues
/// of the loop matrix, with the delay line's shift register).
/// Preconditions: gains with preview given; rate_hz > 0; speeds > 0.
/// Throws std::invalid_argument for a bad rate, speed or missing preview; DesignError if a loop is
/// not stable (spectral radius >= 1).
std::vector<PreviewLoopCheck> verify_preview_loop(const LoopGains& gains, double rate_hz,
                                                  const std::vector<double>& speeds_m_s);

}  // namespace aftc
