// Beyond the paper: Controller I designed for ride comfort on an ISO-weighted generalised plant
// (ISO 2631-1 Wk on zs'', pitch, deflection, tyre load and force penalties, the ISO 8608 road as
// integrated white noise, realistic sensor noise), by H2 (LQG, SLICOT SB10HD) or H-infinity
// (SB10FD in the verified bisection of controller_synthesis.hpp). The controller has the same
// 12 states (14 behind an actuator lag), inputs y and outputs u as the paper's Controller I: run-time components take it
// from a gains file unchanged. Also the exact stationary random-road figures of a loop
// (covariance from a Lyapunov equation, SLICOT SB03MD).
#pragma once

#include <array>

#include "aftc/design/controller_synthesis.hpp"
#include "aftc/model/road_spectrum.hpp"

namespace aftc {

/// SISO system of one section (b2 s^2 + b1 s + b0) / (a2 s^2 + a1 s + a0), a2 != 0.
StateSpace second_order_section(double b2, double b1, double b0, double a2, double a1, double a0);

/// Series connection: u -> first -> second -> y (dimensions must chain).
StateSpace series(const StateSpace& first, const StateSpace& second);

/// ISO 2631-1 Wk as a SISO state-space system: all four sections (8 states), what the metrics
/// filter implements.
StateSpace iso2631_wk_state_space();

/// The design weight standing in for Wk in the 12-state ISO plant: 0.451 (1 + s/wz)/(1 + s/wp) /
/// (1 + s/wt), fz = 1.9 Hz, fp = 6.65 Hz, ft = 10 Hz (2 states): the least-squares-in-log fit of
/// Wk's a-v transition x upward step, within 16% of Wk over 0.5-30 Hz (the band limits at 0.4 and
/// 100 Hz lie outside what the suspension shapes). Evaluation always uses the exact Wk.
StateSpace wk_design_weight();

/// The half-car in deflection coordinates, driven by road velocities (ISO 8608 slope input):
///   xr = [defl_f, defl_r, zuf - zrf, zur - zrr, zs', phi', zuf', zur'],
///   xr' = A xr + B u + G d',  y = C1 xr,  z = C2 xr + D2 u,  tyre loads = Ct xr,
/// with the same u -> y map as halfcar_model's (x, d) form. T maps x to xr at d = 0.
struct RelativeModel {
  Matrix A, B, G, C1, C2, D2, Ct, T;
};
/// Throws DesignError if the road does not enter only through the tyre deflections (a model
/// inconsistency: it is an identity of the half-car equations).
RelativeModel build_relative_model(const HalfCarModel& model);

/// Static wheel loads [N] (front, rear) of the half-car at rest under gravity g.
std::array<double, 2> static_wheel_loads(const VehicleParams& p, double g = 9.81);

/// Road-velocity intensity q [m^2/s^3] of the ISO 8608 road of roughness Gq(n0) at speed v:
/// zr' = sqrt(q) w with E[w(t) w(t')] = delta(t - t'), q = 2 pi^2 n0^2 Gq v, n0 = 0.1 1/m
/// (the road of aftc/runtime/road.hpp with white_noise = iso8608, for n above the cutoff).
double iso8608_velocity_intensity(double gq_m3, double speed_m_s);

/// Generalised plant of the ISO design (weights from IsoDesignConfig; see README):
///   inputs  [w_r (3): unit white noises, road velocities sqrt(q) w_r: the first on both wheels
///            (the paper's studies), the other two on one wheel each (a rear wheel delayed by
///            (a+b)/v is nearly uncorrelated with the front above ~1 Hz); w_l (2): slow loads,
///            first-order low pass at load_corner_hz with RMS load_rms_n, added to each actuator
///            force (payload, the paper's actuator offset faults: they fix the static stiffness);
///            v (4): sensor noise n_i/sqrt(2) v_i (one-sided density n_i);  u (2)]
///   outputs [z (8) = (W zs'', pitch_arm phi'') / comfort_ref, defl / deflection_ref,
///            tyre load / tyre_load_ref, u / force_ref;  y (4) = C1 xr + noise]
/// States [xr (8), W = wk_design_weight (2), loads (2)]: 12, so the controller has 12 states;
/// behind the model's actuator lag (with_actuator_lag) 14.
/// D11 = 0, D12 and D21 of full rank (the H2 and H-infinity problems are regular). Throws
/// DesignError if the model is inconsistent (build_relative_model).
GeneralizedPlant build_iso_generalized_plant(const HalfCarModel& model, const IsoDesignConfig& cfg);

/// Indices of the performance outputs of build_iso_generalized_plant.
enum IsoOutput { kIsoComfort = 0, kIsoPitch = 1, kIsoDeflF = 2, kIsoDeflR = 3, kIsoTyreF = 4,
                 kIsoTyreR = 5, kIsoForceF = 6, kIsoForceR = 7 };

/// H2 norm of a stable strictly proper system: sqrt(trace(C P C')) with A P + P A' + B B' = 0
/// (SB03MD). Throws DesignError if A is not Hurwitz, D != 0, or the solution's residual fails.
double h2_norm(const StateSpace& sys);

/// Stationary covariance P of x' = A x + B w, E[w w'] = W delta: A P + P A' + B W B' = 0 (SB03MD,
/// residual checked). Preconditions: A square, BWBt of A's size (else std::invalid_argument).
/// Throws DesignError if A is not Hurwitz, SB03MD fails, or the residual exceeds
/// 1e-8 (2 ||A|| ||P|| + ||BWBt||).
Matrix lyapunov_covariance(const Matrix& A, const Matrix& BWBt);

/// Disturbance models on the ISO plant: the same road input on both wheels, independent inputs
/// (the two of the H2 cost), the rear wheel seeing the front input rear_delay_s later
/// (24-section Pade), or the slow loads on the actuators.
enum class IsoRoad { Identical, Independent, Delayed, Load };

/// RMS of every performance output of F_l(gp, K) driven by one road model (no sensor noise),
/// from the covariance; K = nullptr is the passive suspension (u = 0): sqrt(diag(C P C')) with
///   A P + P A' + B B' = 0  (lyapunov_covariance; B the road model's input columns).
/// Preconditions: gp from build_iso_generalized_plant, K (if given) with gp's measurements as
/// inputs and control inputs as outputs; rear_delay_s > 0 for IsoRoad::Delayed (ignored else).
/// Throws DesignError from lyapunov_covariance if the loop is not stable (A not Hurwitz), SB03MD
/// fails or the residual check fails; std::invalid_argument (pade_delay) for Delayed with
/// rear_delay_s <= 0.
Vector iso_output_rms(const GeneralizedPlant& gp, const Controller* K, IsoRoad road, double rear_delay_s = 0.0);

/// e^(-s tau) approximated by `sections` first-order all-pass sections (1 - s a)/(1 + s a),
/// a = tau / (2 sections): phase accurate for w << 2 sections / tau. Throws std::invalid_argument
/// for tau <= 0 or sections < 1.
StateSpace pade_delay(double tau_s, int sections);

struct H2Result {
  Controller K;
  double cost = 0;        ///< ||F_l(P,K)||_2 over all inputs (what is minimized), Lyapunov-verified
  double cost_road = 0;   ///< the same over the disturbances only (road and loads, no sensor noise)
  double passive_cost = 0;  ///< ||P_zw||_2 over the same disturbances with K = 0
  double spectral_abscissa = 0;
  double rcond[4] = {0, 0, 0, 0};
};

/// H2-optimal output feedback for gp: minimises ||F_l(P, K)||_2 over internally stabilising K by
/// SLICOT SB10HD (X and Y Riccati equations by SB02RD). The result is re-verified: closed loop
/// stable (max Re eig < 0) and the cost recomputed by a Lyapunov equation.
/// Preconditions: D11 = 0, D12 full column rank, D21 full row rank (build_iso_generalized_plant).
/// Throws DesignError if SB10HD fails (INFO != 0) or verification fails.
H2Result synthesize_h2_controller(const GeneralizedPlant& gp);

/// Output-variance-constrained H2 design (Skelton's iteration): the deflection and tyre-load
/// references of cfg are adjusted, weight_i <- weight_i (rms_i / bound_i)^1.4, until on the
/// bound's road models (same road on both wheels; rear delayed at cfg.constraint_speeds_m_s;
/// for the deflection also the slow loads of IsoRoad::Load) every deflection RMS <= max_deflection_vs_passive x passive and every
/// tyre-load RMS <= max_tyre_load_vs_passive x passive (a KKT point of min comfort subject to
/// them; a bound that stays inactive ends with a vanishing weight).
/// Returns the config with the final references (bounds met within 0.1%, comfort cost changing
/// by <= 1e-5 relative between iterations).
/// Preconditions: model from build_halfcar_model; cfg as validate() requires (references,
/// constraint_speeds_m_s and max_*_vs_passive finite and > 0); not re-checked here.
/// Throws DesignError if it does not converge in 300 iterations, and what it calls throws:
/// synthesize_h2_controller (SB10HD failure, unstable loop), iso_output_rms (lyapunov_covariance),
/// build_iso_generalized_plant.
IsoDesignConfig constrain_iso_references(const HalfCarModel& model, const IsoDesignConfig& cfg);

/// Whether K meets cfg's variance bounds against passive on the bound's road models (0.1% slack):
/// the RMS ratios of iso_output_rms (closed loop / passive) against max_*_vs_passive.
/// Preconditions: K with 4 inputs and 2 outputs that stabilises the ISO plant; cfg as validate()
/// requires (constraint_speeds_m_s > 0). Throws DesignError (from lyapunov_covariance) if K does
/// not stabilise the loop (it does not return false then) or SB03MD fails, and what
/// build_iso_generalized_plant throws.
bool iso_variance_bounds_met(const HalfCarModel& model, const Controller& K, const IsoDesignConfig& cfg);

/// Exact stationary figures of the half-car on a random road with a controller (nullptr: passive), optionally with a first-order
/// actuator lag F' = (u - F)/tau: covariance of [road filter, plant, (actuator), controller,
/// Wk filter (8 states)] from a Lyapunov equation. The road is road.hpp's random road
/// (q' = -2 pi f0 q + 2 pi n0 sqrt(Gq v) w, the white_noise convention of `road`).
struct StationaryFigures {
  bool stable = false;
  double spectral_abscissa = 0;
  double wk_rms = 0;            ///< ISO 2631-1 Wk-weighted zs'' [m/s^2]
  double zs_ddot_rms = 0;       ///< [m/s^2]
  double phi_ddot_rms = 0;      ///< [rad/s^2]
  double defl_rms[2] = {0, 0};  ///< [m]
  double tyre_load_rms[2] = {0, 0};  ///< [N]
  double force_rms[2] = {0, 0};      ///< applied actuator force [N]
};
/// A delayed rear wheel (road.rear_delay_s > 0) is represented by a 24-section Pade delay
/// (pade_delay). Preconditions: speed, roughness and noise intensity > 0, rear delay and tau_s
/// >= 0; throws std::invalid_argument otherwise (random_road_spectrum() of aftc/runtime/road.hpp
/// makes the spectrum of a RoadConfig). An unstable loop returns stable = false with the figures zero.
StationaryFigures stationary_figures(const HalfCarModel& model, const Controller* K, const RandomRoadSpectrum& road,
                                     double actuator_tau_s = 0.0);

/// |zs''/zr| [1/s^2] at frequency f [Hz] with the same road height on both wheels (no delay),
/// controller K (nullptr: passive) behind the model's actuator lag (actuator_time_constant_s):
/// |G(j 2 pi f)| of the plant-controller loop, G(s) = C (sI - A)^-1 B + D, by an LU solve (no Lyapunov equation, no covariance).
/// Preconditions: K (if given) with 4 inputs and 2 outputs (not checked); frequency_hz finite and
/// >= 0. Stability is not checked: an unstable loop gives its transfer function's value, which
/// is no steady-state gain. Throws nothing.
double body_acceleration_gain(const HalfCarModel& model, const Controller* K, double frequency_hz);

}  // namespace aftc
