// Vehicle parameters (paper Table 1) and design settings, loaded from YAML
// (deploy/config/vehicle.yaml) and validated on load. Units are SI unless stated.
#pragma once

#include <array>
#include <optional>
#include <string>

namespace aftc {

/// Half-car parameters. Defaults are the paper's Table 1.
struct VehicleParams {
  double ms = 600.0;      ///< sprung mass [kg]
  double muf = 36.0;      ///< front unsprung mass [kg]
  double mur = 36.0;      ///< rear unsprung mass [kg]
  double Iy = 3000.0;     ///< pitch moment of inertia [kg m^2]
  double kf = 16000.0;    ///< front suspension stiffness [N/m]
  double kr = 16000.0;    ///< rear suspension stiffness [N/m]
  double ktf = 160000.0;  ///< front tyre stiffness [N/m]
  double ktr = 160000.0;  ///< rear tyre stiffness [N/m]
  double cf = 980.0;      ///< front suspension damping [N s/m]
  double cr = 1200.0;     ///< rear suspension damping [N s/m]
  double a = 1.2;         ///< CG to front axle [m]
  double b = 1.5;         ///< CG to rear axle [m]

  bool operator==(const VehicleParams& o) const;
  bool operator!=(const VehicleParams& o) const { return !(*this == o); }
};

/// How the observer gain is made: riccati, lmi, or user (supplied by the user: aftc-design
/// --observer-file; only in gains files).
enum class ObserverMethod { Riccati, Lmi, User };
const char* to_string(ObserverMethod m);

/// How Controller I is designed (design.controller.method):
///  - paper_hinf: the paper's weighted H-infinity problem (eq. 21-24), Sz/Sw/eps_reg below;
///  - iso_h2:     H2 (LQG) output feedback on the ISO-weighted plant (comfort_synthesis.hpp);
///  - iso_hinf:   H-infinity output feedback on the same ISO-weighted plant;
///  - user:       supplied by the user (aftc-design --controller-file), not designed by aftc;
///                only in gains files (a vehicle configuration cannot ask for it).
enum class ControllerMethod { PaperHinf, IsoH2, IsoHinf, User };
const char* to_string(ControllerMethod m);
/// Parses "paper_hinf" | "iso_h2" | "iso_hinf" | "user"; false for anything else.
[[nodiscard]] std::optional<ControllerMethod> parse_controller_method(const std::string& s);

/// The ISO-weighted comfort design (methods iso_h2 and iso_hinf). Each performance output is
/// divided by a reference level (Bryson's rule: the cost counts every output in units of what
/// is acceptable for it), see README "A comfort controller (beyond the paper)".
struct IsoDesignConfig {
  /// ISO 2631-1 Wk-weighted zs'' reference [m/s^2] (Annex C: below 0.315 "not uncomfortable").
  double comfort_ref_m_s2 = 0.315;
  /// Pitch acceleration enters as pitch_arm_m * phi'' [m/s^2] against the same reference
  /// (ISO 2631-1 multiplying factor 0.4 m/rad for pitch on a seat).
  double pitch_arm_m = 0.4;
  /// Actuator force reference [N].
  double force_ref_n = 1000.0;
  /// Suspension deflection and dynamic tyre load references [m, N] of the H2/H-infinity cost
  /// (front, rear). With variance_constraints they are only the starting point: design()
  /// adjusts them (output-variance-constrained LQG, Skelton's iteration) until, on the design
  /// road model, every deflection RMS <= max_deflection_vs_passive x passive and every tyre
  /// load RMS <= max_tyre_load_vs_passive x passive, and stores the final ones.
  std::array<double, 2> deflection_ref_m{0.08 / 3, 0.08 / 3};
  std::array<double, 2> tyre_load_ref_n{1200.0, 1000.0};
  bool variance_constraints = true;
  /// The bounds hold for the same road on both wheels and, at these speeds [m/s], for the rear
  /// wheel delayed by (a + b)/v (a 24-section Pade delay in the covariance).
  std::array<double, 2> constraint_speeds_m_s{20.0 / 3.6, 72.0 / 3.6};
  double max_deflection_vs_passive = 1.0;
  double max_tyre_load_vs_passive = 1.08;  // the limit 1.10 less 2% margin (README)
  /// Slow force disturbances on each actuator in the design (payload changes, actuator offset
  /// faults like the paper's): first-order low pass [Hz] with this RMS [N]. They keep the
  /// controller from softening the suspension's static stiffness.
  double load_corner_hz = 0.1;
  double load_rms_n = 100.0;
  /// Rattle space (+- stroke to the bump stops) [m]: the limit deflection peaks are compared with.
  double rattle_space_m = 0.08;
  /// Road model of the design: ISO 8608 slope (zr' white, independent front and rear),
  /// Gq(n0) [m^3] at a speed [m/s].
  double road_gq_m3 = 256e-6;
  double road_speed_m_s = 20.0;
  /// One-sided sensor noise densities on y [m/s, rad/s, m, m per sqrt(Hz)].
  std::array<double, 4> sensor_noise_density{1e-3, 2e-4, 5e-5, 5e-5};
};

/// Controller I: the paper's weighted H-infinity problem (eq. 21-24).
struct ControllerDesignConfig {
  ControllerMethod method = ControllerMethod::PaperHinf;
  IsoDesignConfig iso;  ///< used by iso_h2 and iso_hinf
  /// Output scaling Sz = diag(zs'', phi'', defl_f, defl_r, uf, ur).
  std::array<double, 6> Sz{6.0, 3.0, 20.0, 20.0, 0.15, 0.15};
  /// Disturbance scaling Sw = diag(zrf, zrr, f~_f, f~_r).
  std::array<double, 4> Sw{0.0014, 0.0014, 1.0, 1.0};
  /// Fictitious sensor noise making the singular problem regular (D21 = [0, eps_reg I]), units of
  /// y; in (0, 1).
  double eps_reg = 1e-3;
  /// H-infinity methods: the central controller is computed at gamma = gamma_backoff * gamma_opt;
  /// in (1, 10].
  double gamma_backoff = 1.05;
  /// Relative width at which the gamma bisection stops; in [1e-12, 1e-2].
  double bisection_rel_tol = 1e-6;
  /// The single-actuator controllers (one actuator stuck): the comfort objective of `iso` with
  /// the pitch weighted this many times more (pitch_arm_m x it; > 0) and the force penalty at
  /// this reference [N] (> 0): one actuator moves heave and pitch together, and with the ISO
  /// weights alone it buys heave with pitch.
  double single_actuator_pitch_weight = 3.0;
  double single_actuator_force_ref_n = 300.0;
};

/// Observer (Theorem 1): augmented robust H-infinity fault observer.
struct ObserverDesignConfig {
  ObserverMethod method = ObserverMethod::Riccati;
  double beta = 0.8;  ///< required bound on ||T_f~w||_inf
  /// Sensor-noise channel De = [0, eps_obs I] making the problem well posed (units of y); > 0.
  double eps_obs = 2e-4;
  /// LMI method only: weight w of trace(Z) in  min trace(P1) + w trace(Z),  [Z Y1'; Y1 P1] >= 0.
  double lmi_gain_weight = 1.0;
};

/// Wheelbase preview (beyond the paper; aftc/design/wheelbase_preview.hpp): the front road is
/// estimated from y, delayed by (a + b)/v and fed forward to the rear. Needs the comfort design
/// (method iso_h2), whose Controller I is the observer-based H2 controller the preview extends.
struct PreviewDesignConfig {
  bool enabled = false;
  /// Each wheel's road height in the estimator: the design road (ISO 8608 iso.road_gq_m3 at
  /// iso.road_speed_m_s), white road velocity through a first-order low pass at this corner [Hz]
  /// (road.hpp's random road: cutoff_per_m x v, 0.22 Hz at 20 m/s).
  double road_corner_hz = 0.2;
  /// The longest preview used [s]: the feed-forward kernel is cut there (it decays with the
  /// closed loop's modes; at speeds with less preview, the wheelbase's time is used).
  double horizon_s = 0.6;
};

struct DesignConfig {
  double fault_gain_n = 50.0;  ///< M = fault_gain_n * I: newtons per fault unit
  ControllerDesignConfig controller;
  ObserverDesignConfig observer;
  PreviewDesignConfig preview;
};

/// The actuators (both alike): a first-order lag from command to force, a force limit and a
/// rate limit. Defaults are the paper's ideal actuator (no lag, no rate limit) with a 3000 N
/// limit. The plant takes its actuator from here unless a scenario's plant section overrides it;
/// the observer models the lag (observer_state_space_with_actuator) and the controller never
/// commands beyond the limits (command_limiter.hpp).
struct ActuatorParams {
  double time_constant_s = 0.0;     ///< first-order lag tau [s]: F' = (u - F) / tau; 0 = ideal
  double force_limit_n = 3000.0;    ///< |u| <= force_limit_n [N]; > 0
  double rate_limit_n_per_s = 0.0;  ///< |du/dt| <= rate_limit_n_per_s [N/s]; 0 = none

  bool ideal() const noexcept { return time_constant_s == 0.0; }
  bool operator==(const ActuatorParams& o) const {
    return time_constant_s == o.time_constant_s && force_limit_n == o.force_limit_n &&
           rate_limit_n_per_s == o.rate_limit_n_per_s;
  }
  bool operator!=(const ActuatorParams& o) const { return !(*this == o); }
};

struct VehicleConfig {
  VehicleParams vehicle;
  ActuatorParams actuator;
  DesignConfig design;
};

class YamlMap;
/// Reads and checks an `actuator` section (time_constant_s, force_limit_n, rate_limit_n_per_s)
/// into `a`; missing fields keep their values. `reject_unknown`: typos are errors.
/// @throws ConfigError naming the file, field and value.
void read_actuator(const YamlMap& m, ActuatorParams& a, bool reject_unknown);

/// Reads design.controller (method, the paper's fields, and the `iso` map) from `k`; used by the
/// vehicle config and the gains file loaders. `reject_unknown`: typos are errors.
void read_controller_design(const YamlMap& k, ControllerDesignConfig& c, bool reject_unknown);

/// Reads and checks a `design.preview` section into `p`; missing fields keep their values.
/// @throws ConfigError naming the file, field and value.
void read_preview_design(const YamlMap& m, PreviewDesignConfig& p, bool reject_unknown);

/// Loads and validates a vehicle/design YAML file. Missing fields keep their defaults; unknown
/// fields, non-numeric values and out-of-range values throw ConfigError naming file, field, value.
VehicleConfig load_vehicle_config(const std::string& path);

/// Validates an in-memory configuration; `source` names it in error messages.
void validate(const VehicleConfig& config, const std::string& source);

}  // namespace aftc
