// Vehicle parameters (paper Table 1) and design settings, loaded from YAML
// (deploy/config/vehicle.yaml) and validated on load. Units are SI unless stated.
#pragma once

#include <array>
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

enum class ObserverMethod { Riccati, Lmi };
const char* to_string(ObserverMethod m);

/// Controller I: the paper's weighted H-infinity problem (eq. 21-24).
struct ControllerDesignConfig {
  /// Output scaling Sz = diag(zs'', phi'', defl_f, defl_r, uf, ur).
  std::array<double, 6> Sz{6.0, 3.0, 20.0, 20.0, 0.15, 0.15};
  /// Disturbance scaling Sw = diag(zrf, zrr, f~_f, f~_r).
  std::array<double, 4> Sw{0.0014, 0.0014, 1.0, 1.0};
  /// Fictitious sensor noise making the singular problem regular (D21 = [0, eps_reg I]), units of y.
  double eps_reg = 1e-3;
  /// The central controller is computed at gamma = gamma_backoff * gamma_opt (> 1).
  double gamma_backoff = 1.05;
  /// Relative width at which the gamma bisection stops.
  double bisection_rel_tol = 1e-6;
};

/// Observer (Theorem 1): augmented robust H-infinity fault observer.
struct ObserverDesignConfig {
  ObserverMethod method = ObserverMethod::Riccati;
  double beta = 0.8;  ///< required bound on ||T_f~w||_inf
  /// Sensor-noise channel De = [0, eps_obs I] making the problem well posed (units of y).
  double eps_obs = 2e-4;
  /// LMI method only: weight w of trace(Z) in  min trace(P1) + w trace(Z),  [Z Y1'; Y1 P1] >= 0.
  double lmi_gain_weight = 1.0;
};

struct DesignConfig {
  double fault_gain_n = 50.0;  ///< M = fault_gain_n * I: newtons per fault unit
  ControllerDesignConfig controller;
  ObserverDesignConfig observer;
};

struct VehicleConfig {
  VehicleParams vehicle;
  DesignConfig design;
};

/// Loads and validates a vehicle/design YAML file. Missing fields keep their defaults; unknown
/// fields, non-numeric values and out-of-range values throw ConfigError naming file, field, value.
VehicleConfig load_vehicle_config(const std::string& path);

/// Validates an in-memory configuration; `source` names it in error messages.
void validate(const VehicleConfig& config, const std::string& source);

}  // namespace aftc
