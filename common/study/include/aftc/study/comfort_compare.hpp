// Side-by-side comparison of suspension designs (passive, the paper's Controller I, the ISO
// comfort designs): ISO 2631-1 comfort, deflection against the rattle space, dynamic tyre load
// and actuator force on class-C random roads and the paper's bump, simulated by the reference
// loop (simulation.hpp) and, for stationary random roads without rear delay, also computed
// exactly from the closed-loop covariance; robustness to an actuator lag and a heavier body;
// the body-acceleration frequency response. Used by `aftc-design --compare`.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "aftc/design/comfort_synthesis.hpp"
#include "aftc/design/design.hpp"
#include "aftc/runtime/road.hpp"

namespace aftc {

/// One design in the comparison; design == nullptr is the passive suspension.
struct CompareDesign {
  std::string name;
  const DesignResult* design = nullptr;
};

/// One road case of the comparison.
struct CompareCase {
  std::string name;  ///< e.g. "C_72kmh_delayed"
  RoadConfig road;
  double duration_s = 10.0;
};

/// The comparison's road cases: class C at 20 and 72 km/h, rear identical and delayed, each
/// random_duration_s long (seeded), and the paper's bump (10 s).
/// Throws std::invalid_argument if random_duration_s < 10.
std::vector<CompareCase> standard_compare_cases(double random_duration_s, std::uint64_t seed);

/// Figures of one design on one road case. Simulated (sampled loop at 1 kHz, Controller I,
/// no fault); exact_* from the covariance where the road is stationary without delay (else < 0).
struct CompareRow {
  std::string design, road_case;
  double wk_rms = 0, vdv = 0;          ///< ISO 2631-1 Wk-weighted zs'' [m/s^2], VDV [m/s^1.75]
  double zs_ddot_rms = 0, phi_ddot_rms = 0;
  double defl_rms[2] = {0, 0}, defl_peak[2] = {0, 0};  ///< [m] front, rear
  double defl_peak_vs_rattle = 0;      ///< max peak / rattle space
  double tyre_load_rel_rms[2] = {0, 0};  ///< dynamic tyre load RMS / static wheel load
  double force_rms[2] = {0, 0};        ///< [N]
  double exact_wk_rms = -1, exact_zs_ddot_rms = -1, exact_defl_rms[2] = {-1, -1}, exact_tyre_load_rel_rms[2] = {-1, -1};
  bool interrupted = false;  ///< the simulation was stopped on request: no figures
};

/// Evaluates `d` on `c` (vehicle and fault gain from `carrier`, whose observer/controller cores
/// also run the passive case). Throws std::runtime_error if the simulation fails. `stop` (if
/// given) is passed to run_case: once set, the row comes back with interrupted = true only.
CompareRow evaluate_design(const CompareDesign& d, const CompareCase& c, const DesignResult& carrier,
                           double rattle_space_m, const std::atomic<bool>* stop = nullptr);

/// Robustness of a design: stability and the comfort gain against the passive car under the
/// same condition (exact covariance, class C at `speed_m_s`, no rear delay).
struct RobustnessRow {
  std::string design, condition;  ///< condition: "nominal", "actuator_lag_10ms", "body_mass_plus_20pct"
  bool stable = false;
  double spectral_abscissa = 0;
  double sampled_spectral_radius = 0;  ///< the loop sampled at 1 kHz (ZOH), < 1: stable
  double wk_rms = 0, passive_wk_rms = 0;
  double wk_change = 0;  ///< wk_rms / passive_wk_rms - 1
  double tyre_change = 0, defl_change = 0;  ///< worst of front/rear, relative to passive
};
/// Conditions: nominal (the actuator the design assumes); its first-order lag 10 ms longer;
/// sprung mass +20% (ms only, Iy kept).
std::vector<RobustnessRow> robustness(const CompareDesign& d, const VehicleParams& vehicle, double speed_m_s);

/// |zs''/zr| [1/s^2] of every design at `frequencies_hz` (same road on both wheels); one vector
/// per design, in the order given.
std::vector<std::vector<double>> body_acceleration_response(const std::vector<CompareDesign>& designs,
                                                            const VehicleParams& vehicle,
                                                            const std::vector<double>& frequencies_hz);

}  // namespace aftc
