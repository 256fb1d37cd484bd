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
// Reconfiguration (Controller II, isolation enabled; fault_isolation.hpp tells the kind):
//   additive, or loss with loss_response compensate: as above (the paper's Controller II)
//   loss, rescale: u_i = uN_i / max(eff_hat, min_effectiveness), no compensation on i
//   stuck:  no compensation on i; its command holds the isolated stuck force F_i:
//           u_i = F_i + (uN_i - lowpass(uN_i)) + p_i, Controller I's fast part (low-pass time
//           constant stuck_hold_s) and a probe p_i = stuck_probe_n sin(2 pi stuck_probe_hz t),
//           which is also in the isolator's instrument: a release moves the force by these only,
//           and the isolator sees the freed actuator follow them; while an actuator is stuck the other one is
//           compensated only if its own isolation shows a fault, and not in the settle_s after
//           the stuck isolation (its estimate still holds the transient of the stuck gap); after
//           a release the freed one only after settle_s (its estimate still holds the stuck gap as it decays);
//           compensation fades in and out over return_fade_s (the other's out from its value
//           the sample one is isolated stuck: the live estimate then carries the stuck gap's
//           transient)
// The isolator compares M f_hat with the command filtered as the estimate is: by linearity of
// the observer, f_hat(y, u) = f_hat(y, 0) + f_hat(0, u), and -M f_hat(0, u) is the command through
// the fault-estimation filter T (DC gain 1); u_T + M f_hat is then T applied to the applied force.
//   return: when i leaves stuck/rescale, u_i fades from the reconfigured to the nominal law
//           over return_fade_s.
// Actuator limits (the gains' actuator: force_limit_n, rate_limit_n_per_s): every command is
// clipped to |u_i| <= force_limit_n and |u_i[k] - u_i[k-1]| <= rate_limit T; ControllerOutput
// tells which were limited. Anti-windup by conditioning (anti_windup.hpp; Kothare et al. 1994):
//   xc_{k+1} = Ad xc_k + Bd y_k + Gd (u_lim,k - u_k),
// Gd the ZOH of the gains' Lc at the loop rate: Controller I's state follows the command the
// actuator can apply instead of integrating what the limit took away; of Controller II's cut,
// only the part Controller I's own command causes (controller_i_deficit). While nothing is
// limited Controller I runs bit for bit as without it.
#pragma once

#include <algorithm>
#include <array>
#include <optional>
#include <string>

#include "aftc/config/config_error.hpp"

#include "aftc/model/gains.hpp"
#include "aftc/model/halfcar_model.hpp"
#include "aftc/runtime/fault_isolation.hpp"
#include "aftc/runtime/observer_core.hpp"
#include "aftc/runtime/single_actuator_control.hpp"
#include "aftc/runtime/status.hpp"
#include "aftc/runtime/wheelbase_preview.hpp"
#include "aftc/model/sampled_gains.hpp"

namespace aftc {

/// The conditioning input a - u of one actuator [N]: of the total command's cut by the limits
/// (limited - unlimited total, total_cut_n), the part that Controller I's command alone would
/// suffer (the same limits applied to it alone, own_cut_n), never more than the total cut nor of
/// the other sign. 0 when the total is not limited; total_cut_n when there is no compensation.
inline double controller_i_deficit(double total_cut_n, double own_cut_n) noexcept {
  return std::clamp(own_cut_n, std::min(total_cut_n, 0.0), std::max(total_cut_n, 0.0));
}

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

/// The reconfigured law per actuator from the isolated kinds (see the file comment). Shared by
/// the sampled controller core and the continuous reference loop.
class Reconfiguration {
 public:
  Reconfiguration(const IsolationConfig& config, double rate_hz);
  void reset() noexcept;
  /// One sample: the isolation states after this sample, Controller I's part of the last
  /// command [N] (the stuck hold's low-pass follows it) and Controller II's compensation of this
  /// sample [N] (the sample one actuator is isolated stuck, the other's is frozen at it and faded
  /// out from there: the live estimate then carries the stuck gap's transient).
  void update(const IsolationState& front, const IsolationState& rear, const std::array<double, 2>& uN_prev,
              const std::array<double, 2>& uC_now) noexcept;
  /// From the two parts of Controller II, the command u and the compensation part actually used
  /// (uC_used = u - uN where the law differs from Controller II, else uC bit for bit).
  void apply(const double* uN, const double* uC, double* u, double* uC_used) const noexcept;
  double weight(int i) const noexcept { return weight_[i]; }  ///< of the reconfigured law
  /// A single-actuator controller exists for actuator i (it takes over i while the other is stuck).
  void enable_takeover(int i, bool available) noexcept { takeover_available_[i] = available; }
  /// Weight [0, 1] of the single-actuator controller's command in actuator i's Controller I
  /// part: 1 while the other actuator is stuck, faded in and out over return_fade_s.
  double takeover(int i) const noexcept { return takeover_[i]; }
  /// The probe added to actuator i's command this sample [N] (0 unless it holds a stuck force).
  double probe(int i) const noexcept { return probe_[i]; }
  /// Everything apply() and takeover() read besides their arguments: two equal laws give the
  /// same command for the same parts (the continuous loop restarts its integration only when
  /// the law changed).
  struct Law {
    std::array<double, 2> weight, gate, divisor, hold_force, lowpass, probe, takeover, frozen_uC;
    std::array<bool, 2> hold, frozen;
    bool operator==(const Law& o) const noexcept {
      return weight == o.weight && gate == o.gate && divisor == o.divisor && hold_force == o.hold_force &&
             lowpass == o.lowpass && probe == o.probe && takeover == o.takeover && frozen_uC == o.frozen_uC &&
             hold == o.hold && frozen == o.frozen;
    }
    /// The law that leaves Controller II as it is (a fresh Reconfiguration's, or none).
    static Law unchanged() noexcept {
      return {{0, 0}, {1, 1}, {1, 1}, {0, 0}, {0, 0}, {0, 0}, {0, 0}, {0, 0}, {false, false}, {false, false}};
    }
  };
  /// The law, with what apply() does not read for it left at zero (a stuck hold's force,
  /// low-pass and probe while no hold is on; all of the law where Controller II is unchanged).
  Law law() const noexcept;

 private:
  IsolationConfig config_;
  double return_per_step_ = 1.0;
  std::array<double, 2> gate_{1, 1};          // Controller II's compensation on i, faded [0, 1]
  std::array<long, 2> settle_{0, 0};          // samples left with compensation held off after stuck
  std::array<long, 2> after_other_stuck_{0, 0};  // the same, after the other was isolated stuck
  std::array<bool, 2> was_stuck_{false, false};
  long settle_samples_ = 1;
  std::array<double, 2> weight_{};            // weight of the reconfigured law on i
  std::array<double, 2> divisor_{1, 1};       // reconfigured law: uN_i / divisor_i
  // The stuck hold (reconfigured law while stuck): hold_force_i + uN_i - lowpass_i.
  double hold_alpha_ = 1.0;                   // low-pass step T / (stuck_hold_s + T)
  std::array<bool, 2> hold_{false, false};
  std::array<double, 2> hold_force_{0, 0};    // the stuck force as last isolated [N]
  std::array<double, 2> lowpass_{0, 0};       // Controller I's part, low-passed [N]
  double probe_phase_step_ = 0;               // 2 pi stuck_probe_hz T
  std::array<long, 2> probe_samples_{0, 0};   // samples since the hold began
  std::array<double, 2> probe_{0, 0};
  std::array<bool, 2> takeover_available_{false, false};
  std::array<double, 2> takeover_{0, 0};
  // The compensation frozen the sample the other actuator was isolated stuck [N], faded out by
  // the gate in place of the live one until the gate is 0 (a fade back in uses the live one).
  std::array<bool, 2> frozen_{false, false};
  std::array<double, 2> frozen_uC_{0, 0};
};

/// Controller II's isolation pipeline, the one every loop runs (ControllerCore and the continuous
/// reference loop of aftc-sim): the commands seen through the fault-estimation filter, the
/// isolator on them and on the estimate, and the reconfiguration on the isolated kinds. Per
/// sample, in this order:
///   advance(u_prev, uN_prev)            the last command (as applied) and its Controller I part
///   isolate(f_hat, valid, t, reconfig, uC)  isolator on a valid estimate; reconfiguration if reconfig
///   (then the command is formed: reconfiguration().apply, the takeover, the limits)
/// Pure; noexcept after construction; does not allocate.
/// Whether the healthy actuator takes the design's single-actuator controller while the other
/// is stuck: isolation enabled and stuck_response takeover, or auto with both single-actuator
/// controllers designed for the comfort objective under a comfort Controller I.
bool takes_over(const IsolationConfig& isolation, const LoopGains& design) noexcept;

class IsolationPipeline {
 public:
  /// Throws std::invalid_argument / InvalidSetting as ObserverCore and FaultIsolator.
  IsolationPipeline(const LoopGains& design, const IsolationConfig& config, double rate_hz);
  void reset() noexcept;
  void advance(const std::array<double, kInputs>& u_prev, const std::array<double, kInputs>& uN_prev) noexcept;
  /// f_hat [fault units]; an invalid estimate is not isolated on (the states hold).
  /// uC_now: Controller II's compensation of this sample [N] (Reconfiguration::update).
  void isolate(const std::array<double, kFaults>& f_hat, bool estimate_valid, double t_s, bool reconfigures,
               const std::array<double, kInputs>& uC_now) noexcept;
  const IsolationState& state(int i) const noexcept { return isolator_.state(i); }
  /// The stuck force each actuator holds as isolated [N] (0: not stuck).
  std::array<double, kInputs> stuck_forces() const noexcept;
  /// The total command as the fault estimate sees it [N] (for the record).
  const std::array<double, kInputs>& command_seen() const noexcept { return command_seen_; }
  const FaultIsolator& isolator() const noexcept { return isolator_; }
  const Reconfiguration& reconfiguration() const noexcept { return reconfiguration_; }
  void enable_takeover(int i, bool available) noexcept { reconfiguration_.enable_takeover(i, available); }

 private:
  Eigen::Matrix2d M_;
  FaultIsolator isolator_;
  Reconfiguration reconfiguration_;
  // The observer's response to a command alone (y = 0): -M f_hat of it is that command as the
  // fault estimate sees it (the same 2 x 2 filter T). Per actuator j for the total command
  // (element i of actuator j's response is T_ij u_j), and for uN (the instrument, T uN).
  std::array<ObserverCore, kInputs> command_response_;
  ObserverCore nominal_response_;
  FaultIsolator::Sample sample_;
  std::array<double, kInputs> command_seen_{};
  std::array<double, kInputs> uN_prev_{};  // Controller I's part of the last command [N]
};

struct ControllerInput {
  std::array<double, kMeasurements> y{};
  std::array<double, kFaults> f_hat{};
  double residual_norm = 0;
  bool estimate_valid = true;  ///< false: no usable estimate (compensation is then withheld)
  /// The command really applied over the last period, when known (the plant's sample carries
  /// it: a late command is replaced by the held one). Unknown: the last command computed.
  std::array<double, kInputs> u_applied_prev{};
  bool u_applied_known = false;
};

struct ControllerOutput {
  std::array<double, kInputs> u{};   ///< total command [N]
  std::array<double, kInputs> uN{};  ///< Controller I part [N]
  std::array<double, kInputs> uC{};  ///< compensation part [N]
  bool compensation_on = false;  ///< compensation requested (the weight may still be fading)
  bool fault_detected = false;
  double compensation_weight = 0;  ///< w in [0, 1]
  std::array<IsolationState, kInputs> isolation{};  ///< per actuator, after this sample
  std::array<double, kInputs> reconfigured{};       ///< weight of the reconfigured law, [0, 1]
  std::array<double, kInputs> command_seen{};       ///< the command as the fault estimate sees it [N]
  /// Weight of the single-actuator controller in each actuator's Controller I part [0, 1]
  /// (uN reports the blend: (1 - s) Controller I + s single-actuator controller).
  std::array<double, kInputs> takeover{};
  /// The command was clipped to the actuator's force or rate limit this sample.
  std::array<bool, kInputs> limited{};
  /// The wheelbase preview (wheelbase_preview.hpp): its part of uN [N], its weight and
  /// confidence, and why it is withheld (Off: the gains have none, or it is disabled).
  std::array<double, kInputs> preview{};
  double preview_weight = 0;
  double preview_confidence = 0;
  PreviewState preview_state = PreviewState::Off;
  double road_height_front = 0;  ///< the estimator's front road height [m]
  double preview_speed_measured = 0;  ///< the speed the measured wheelbase delay shows [m/s] (0: none)
};

class ControllerCore {
 public:
  /// Throws std::invalid_argument for a bad rate or diagnosis config, for Controller I matrices
  /// that do not fit (n x n, n x 4, 2 x n, 2 x 4), or for a discrete Controller I at another rate.
  ControllerCore(const LoopGains& design, double rate_hz, const DiagnosisConfig& diagnosis,
                 ControllerType type = ControllerType::II, CompensationMode mode = CompensationMode::Auto,
                 const IsolationConfig& isolation = IsolationConfig{}, const PreviewConfig& preview = PreviewConfig{});

  void reset() noexcept;
  /// Computes u_k and advances the controller state. Returns InvalidInput (output untouched,
  /// state unchanged) if an input is not finite. t_s is the sample time (for the record only).
  Status step(const ControllerInput& in, double t_s, ControllerOutput& out) noexcept;

  void set_type(ControllerType t) noexcept { switch_.set_type(t); }
  void set_mode(CompensationMode m) noexcept { switch_.set_mode(m); }
  ControllerType type() const noexcept { return switch_.type(); }
  CompensationMode mode() const noexcept { return switch_.mode(); }
  /// Controller II reconfigures on the isolated kind (only if the isolation config enables it);
  /// false: every fault compensated as additive (the paper's). Isolation is diagnosed either way.
  void set_reconfigure(bool on) noexcept { reconfigure_ = on && isolation_.isolator().config().enabled; }
  bool reconfigure() const noexcept { return reconfigure_; }
  /// Samples whose command on actuator i was limited since the last reset.
  long limited_samples(int i) const noexcept { return limited_samples_[i]; }
  /// Controller I runs with anti-windup conditioning (the gains carry K_conditioning).
  bool conditioned() const noexcept { return Gd_.size() > 0; }
  /// The gains carry a wheelbase preview (it runs while enabled and allowed).
  bool has_preview() const noexcept { return preview_.has_value(); }
  /// The speed the preview believes [m/s] (live; <= 0 or non-finite: unknown, withheld).
  void set_speed(double speed_m_s) noexcept {
    if (preview_) preview_->set_speed(speed_m_s);
  }
  void set_preview(bool on) noexcept {
    if (preview_) preview_->set_enabled(on);
  }
  const WheelbasePreview* preview() const noexcept { return preview_ ? &*preview_ : nullptr; }

 private:
  /// Controller II's reconfigured law: the takeover blend into uN_used, then the law per actuator.
  void reconfigure_command(const std::array<double, kInputs>& u_single, Eigen::Vector2d& uN_used,
                           const Eigen::Vector2d& uC, ControllerOutput& out) noexcept;
  /// u within the force limit and, from the last command of actuator i, the rate limit [N].
  double within_limits(int i, double u) const noexcept;
  /// Clips out.u to the force and rate limits; sets out.limited and counts.
  void limit_command(ControllerOutput& out) noexcept;
  /// The preview's sample: its gate from the loop's state, and its part added to uN and to
  /// Controller I's next state.
  void apply_preview(const ControllerInput& in, Eigen::Vector2d& uN, ControllerOutput& out) noexcept;
  /// Adds the conditioning term Gd (u_lim - u) to xc_next_ (see the file comment).
  void condition(const std::array<double, kInputs>& u_unlimited, const ControllerOutput& out) noexcept;
  // Controller I of any order n (the built-in designs: 12), sampled at the loop rate.
  Matrix Ad_;                                        // n x n
  Matrix Bd_;                                        // n x 4
  Matrix C_;                                         // 2 x n
  Eigen::Matrix<double, kInputs, kMeasurements> D_;
  Eigen::VectorXd xc_, xc_next_;                     // n (allocated at construction only)
  Eigen::Matrix2d M_;
  Matrix Gd_;                                        // n x 2 conditioning (empty: none)
  Eigen::Vector2d condition_in_ = Eigen::Vector2d::Zero();
  double force_limit_n_ = 3000.0;
  double rate_step_n_ = 0.0;                         // rate limit x T [N per sample]; 0: none
  std::array<long, kInputs> limited_samples_{};
  CompensationSwitch switch_;
  IsolationPipeline isolation_;
  SingleActuatorControl single_;  // takes over the healthy actuator while the other is stuck
  std::optional<WheelbasePreview> preview_;  // the gains' wheelbase preview (none: nullopt)
  std::array<double, kMeasurements> last_y_{};
  std::array<double, kFaults> last_f_hat_{};  // the last valid estimate's (0 if none) [fault units]
  bool reconfigure_ = true;
  bool has_last_command_ = false;                      // a command was computed since the reset
  std::array<double, kInputs> last_u_{}, last_uN_{};  // it, and its Controller I part
};

}  // namespace aftc
