// Controller core: Controller I (the weighted H-infinity K(s), discretized exactly at the loop
// rate) plus fault compensation uC = -M f_hat (Controller II), with the auxiliary diagnosis that
// decides when compensation acts. Pure; time injected.
//
//   inputs per sample k: y_k [zs' m/s, phi' rad/s, defl_f m, defl_r m], f_hat_k [fault units]
//   uN_k = Cc xc_k + Dc y_k,  xc_{k+1} = Ad xc_k + Bd y_k          [N]
//   uC_k = -M f_hat_k if compensation is on, else 0                 [N]
//   u_k  = uN_k + uC_k (Controller II), uN_k (Controller I), 0 (passive)
// Diagnosis (mode auto): compensation switches on when max_i |signal_i| > on_threshold for
// confirm_samples consecutive samples, and off when it stays below off_threshold for release_s.
// The signal is |f_hat| [fault units] or the observer's scaled residual norm. Switching is
// bumpless: uC = -w M f_hat with a weight w that ramps over fade_s.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "aftc/config/config_error.hpp"

#include "aftc/model/gains.hpp"
#include "aftc/model/halfcar_model.hpp"
#include "aftc/runtime/status.hpp"
#include "aftc/model/sampled_gains.hpp"

namespace aftc {

enum class ControllerType { Passive, I, II };
enum class CompensationMode { Auto, On, Off };
const char* to_string(ControllerType c);
const char* to_string(CompensationMode m);
[[nodiscard]] std::optional<ControllerType> parse_controller_type(const std::string& s);      // passive | I | II
[[nodiscard]] std::optional<CompensationMode> parse_compensation_mode(const std::string& s);  // auto | on | off

struct DiagnosisConfig {
  std::string signal = "f_hat";   ///< f_hat | residual
  double on_threshold = 0.25;     ///< [fault units] (or residual units); 6x the largest fault-free |f_hat| measured (README)
  double off_threshold = 0.1;     ///< < on_threshold (hysteresis)
  int confirm_samples = 5;        ///< consecutive samples above on_threshold
  double release_s = 0.5;         ///< time below off_threshold before switching off [s]
  /// Bumpless transfer: the compensation weight ramps 0 -> 1 (and back) linearly over fade_s
  /// instead of stepping, so that switching does not kick the wheel-hop modes (0: step).
  double fade_s = 0.0;
};
/// Checks the rules of a diagnosis config (ranges, off_threshold < on_threshold).
/// @throws InvalidSetting naming the field and the rule broken.
void validate_diagnosis_config(const DiagnosisConfig& c);

/// Threshold-with-hysteresis fault diagnosis.
class FaultDiagnosis {
 public:
  FaultDiagnosis(const DiagnosisConfig& config, double rate_hz);
  void reset() noexcept;
  /// Updates with the current signal magnitude; returns the detection state.
  bool update(double magnitude) noexcept;
  bool detected() const noexcept { return detected_; }
  bool uses_residual() const noexcept { return use_residual_; }

 private:
  DiagnosisConfig config_;
  bool use_residual_ = false;
  int release_samples_ = 1;
  int above_ = 0;
  int below_ = 0;
  bool detected_ = false;
};

/// When compensation acts: the diagnosis, the mode (auto/on/off), the controller type, and the
/// bumpless fade. Shared by the sampled controller core and the continuous reference loop.
class CompensationSwitch {
 public:
  CompensationSwitch(const DiagnosisConfig& config, double rate_hz, ControllerType type, CompensationMode mode);
  void reset() noexcept;
  /// One sample: returns the compensation weight w in [0, 1].
  double update(double magnitude, bool estimate_valid) noexcept;
  bool detected() const noexcept { return diagnosis_.detected(); }
  bool requested() const noexcept { return requested_; }
  double weight() const noexcept { return weight_; }
  bool uses_residual() const noexcept { return diagnosis_.uses_residual(); }
  void set_type(ControllerType t) noexcept { type_ = t; }
  void set_mode(CompensationMode m) noexcept { mode_ = m; }
  ControllerType type() const noexcept { return type_; }
  CompensationMode mode() const noexcept { return mode_; }

 private:
  FaultDiagnosis diagnosis_;
  ControllerType type_;
  CompensationMode mode_;
  double fade_per_step_ = 1.0;
  double weight_ = 0.0;
  bool requested_ = false;
};

struct ControllerInput {
  std::array<double, kMeasurements> y{};
  std::array<double, kFaults> f_hat{};
  double residual_norm = 0;
  bool estimate_valid = true;  ///< false: no usable estimate (compensation is then withheld)
};

struct ControllerOutput {
  std::array<double, kInputs> u{};   ///< total command [N]
  std::array<double, kInputs> uN{};  ///< Controller I part [N]
  std::array<double, kInputs> uC{};  ///< compensation part [N]
  bool compensation_on = false;  ///< compensation requested (the weight may still be fading)
  bool fault_detected = false;
  double compensation_weight = 0;  ///< w in [0, 1]
};

class ControllerCore {
 public:
  /// Throws std::invalid_argument for a bad rate or diagnosis config.
  ControllerCore(const LoopGains& design, double rate_hz, const DiagnosisConfig& diagnosis,
                 ControllerType type = ControllerType::II, CompensationMode mode = CompensationMode::Auto);

  void reset() noexcept;
  /// Computes u_k and advances the controller state. Returns InvalidInput (output untouched,
  /// state unchanged) if an input is not finite. t_s is the sample time (for the record only).
  Status step(const ControllerInput& in, double t_s, ControllerOutput& out) noexcept;

  void set_type(ControllerType t) noexcept { switch_.set_type(t); }
  void set_mode(CompensationMode m) noexcept { switch_.set_mode(m); }
  ControllerType type() const noexcept { return switch_.type(); }
  CompensationMode mode() const noexcept { return switch_.mode(); }

 private:
  static constexpr int kOrder = kStates + 4;  // Controller I order (gains files enforce it)
  Eigen::Matrix<double, kOrder, kOrder> Ad_;
  Eigen::Matrix<double, kOrder, kMeasurements> Bd_;
  Eigen::Matrix<double, kInputs, kOrder> C_;
  Eigen::Matrix<double, kInputs, kMeasurements> D_;
  Eigen::Matrix<double, kOrder, 1> xc_, xc_next_;
  Eigen::Matrix2d M_;
  CompensationSwitch switch_;
};

}  // namespace aftc
