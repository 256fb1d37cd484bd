// The whole design of aftc for one vehicle: model, Controller I (H-infinity), observer
// (Theorem 1), and their verification. Components call design() at start-up or load the same
// result from a gains file (gains_file.hpp).
#pragma once

#include "aftc/design/controller_synthesis.hpp"
#include "aftc/model/halfcar_model.hpp"
#include "aftc/design/observer_synthesis.hpp"
#include "aftc/design/wheelbase_preview.hpp"
#include "aftc/config/vehicle_config.hpp"

namespace aftc {

/// Pole extremes of a closed loop [rad/s].
struct PoleSummary {
  double max_real = 0;      ///< largest real part (< 0: stable)
  double min_real = 0;      ///< most negative real part
  double max_modulus = 0;   ///< fastest pole
  double min_modulus = 0;   ///< slowest pole
};
PoleSummary summarize_poles(const Matrix& A);

/// Poles of the loop of the vehicle (8 states) and Controller I (u = K y, any order).
PoleSummary vehicle_controller_loop_poles(const HalfCarModel& model, const Controller& K);

/// Gains and verified figures. Everything the run-time components need is in the LoopGains base.
/// The gains (config, K, L, M: aftc/model/gains.hpp) are what the run-time cores take.
struct DesignResult : LoopGains {

  // Verified figures (recomputed after synthesis, or stored in a gains file).
  double gamma_opt = 0;
  double gamma = 0;
  double hinf_norm_verified = 0;      ///< AB13DD norm of the regularised design loop
  double hinf_norm_sweep = 0;         ///< same, frequency sweep
  double hinf_peak_frequency_rad_s = 0;
  double passive_norm = 0;            ///< K = 0
  double beta = 0;
  double observer_norm_verified = 0;  ///< ||T_f~w|| AB13DD
  double observer_norm_sweep = 0;
  ObserverMethod observer_method = ObserverMethod::Riccati;
  bool closed_loop_stable = false;
  PoleSummary controller_loop_poles;  ///< plant + Controller I
  PoleSummary observer_poles;         ///< Aef - L Ce
  int sb10fd_calls = 0;
  // H2 method (iso_h2), from Lyapunov equations; zero for the H-infinity methods (whose gamma,
  // hinf_norm_* and passive_norm are in turn zero for iso_h2).
  double h2_cost = 0;          ///< ||F_l(P,K)||_2 over all inputs (what the design minimises)
  double h2_cost_optimal = 0;  ///< the optimum for the stored configuration, recomputed (SB10HD)
  double h2_cost_road = 0;     ///< ||F_l(P,K)||_2 over the disturbances (road and loads), no sensor noise
  double passive_h2_cost = 0;  ///< K = 0, the same disturbances
  /// Read from a gains file: the loop rate of its sampled matrices [Hz] (0: not from a file).
  double sampled_rate_hz = 0;
  /// The single-actuator controllers (LoopGains::single_actuator), as synthesized and as
  /// verified: for the comfort objective (LoopGains::single_actuator_comfort, what design()
  /// makes: the ISO plant's H2 synthesis) the H2 cost both; else (the paper's weighting) the bound
  /// gamma and the verified H-infinity norm.
  std::array<double, 2> single_actuator_synthesized{};
  std::array<double, 2> single_actuator_verified{};
  /// The wheelbase preview's sampled loops (LoopGains::preview given), at kPreviewCheckRateHz and
  /// the speeds of design.controller.iso.constraint_speeds_m_s and their geometric mean.
  std::vector<PreviewLoopCheck> preview_loops;
  /// The H2 cost with the rear road known over the horizon (perfect_preview_h2_cost; 0: no preview).
  double preview_h2_cost = 0;
};

/// The loop rate the preview's stability is verified at [Hz] (the components' default).
constexpr double kPreviewCheckRateHz = 1000.0;

/// Synthesizes Controller I (by config.design.controller.method) and the observer for `config`
/// and verifies both (stability; H-infinity methods: AB13DD norms cross-checked by frequency
/// sweeps; iso_h2: H2 cost by Lyapunov, optimality and variance bounds). For iso_h2/iso_hinf
/// with variance_constraints the result's config holds the final deflection/tyre references.
/// Throws DesignError if any check fails. Pure: reads no clock (callers time it).
DesignResult design(const VehicleConfig& config);

/// Figures of the digital implementation at a sample rate: Controller I and the observer
/// discretized exactly (ZOH, discretize.hpp), the plant too, and the sampled loops' stability.
struct SampledFigures {
  double rate_hz = 0;
  double controller_loop_spectral_radius = 0;  ///< ZOH plant + discrete Controller I (< 1: stable)
  double observer_spectral_radius = 0;         ///< discrete observer error dynamics (< 1: stable)
};
/// Preconditions: rate_hz > 0. Throws std::invalid_argument otherwise.
SampledFigures sampled_figures(const DesignResult& design, double rate_hz);

/// Re-verifies stored gains against the model of `result.config` (used on gains files): checks
/// closed-loop stability, recomputes the norms, and throws DesignError if a norm exceeds its
/// bound (gamma, beta), if a stored wheelbase preview differs from the one redesigned for the
/// stored configuration and Controller I (1e-6 relative) or one of its sampled loops is not
/// stable, or, for iso_h2, if the H2 cost exceeds the recomputed optimum for the
/// stored configuration by more than 1e-6 relative or the variance bounds are not met.
void verify_design(DesignResult& result);

}  // namespace aftc
