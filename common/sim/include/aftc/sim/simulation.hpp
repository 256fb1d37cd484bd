// The single-process reference run: plant, observer and controller cores stepped together
// exactly as the distributed components step them (sampled mode), or integrated together with
// the plant by CVODE (continuous mode, the paper's setting).
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "aftc/design/design.hpp"
#include "aftc/sim/metrics.hpp"
#include "aftc/sim/scenario.hpp"

namespace aftc {

/// One recorded sample (at the record rate, 1 kHz by default).
struct SimRecord {
  double t = 0;
  double road_f = 0, road_r = 0;
  std::array<double, kMeasurements> y{};
  PlantTruth truth;
  std::array<double, 2> u{}, uN{}, uC{};
  std::array<double, 2> f_true{};  ///< true fault in fault units (force - u_cmd)/M
  std::array<double, 2> f_hat{};   ///< estimate used at this sample [fault units]
  bool detected = false;
  bool compensation_on = false;
  std::array<IsolationState, 2> isolation{};  ///< per actuator (fault_isolation.hpp)
  std::array<double, 2> reconfigured{};       ///< weight of the reconfigured law per actuator
  std::array<double, 2> command_seen{};       ///< the command as the fault estimate sees it [N]
  std::array<bool, 2> limited{};              ///< the command was clipped to the actuator's limits
  // The wheelbase preview (ControllerOutput's fields): its part of uN [N], weight, confidence, state.
  std::array<double, 2> preview{};
  double preview_weight = 0;
  double preview_confidence = 0;
  PreviewState preview_state = PreviewState::Off;
  double road_height_front = 0;             ///< the estimator's front road height [m]
  double speed_measured = 0;                ///< the speed the measured wheelbase delay shows [m/s] (0: none)
  // How the command came about (a single-process run: always fresh, estimate of this sample).
  bool estimate_valid = true;   ///< the controller had a usable fault estimate
  long long estimate_age = 0;   ///< samples between this sample and the estimate used
  bool command_late = false;    ///< the plant held the previous command (none in time)
  bool command_missing = false; ///< no controller: the actuators were in the safe state
  long long stamp_ns = 0;       ///< DDS runs: CLOCK_MONOTONIC when the plant published it (0 here)
};

/// The indicators of report.json ("rms" keys), in this order.
extern const std::vector<std::string> kIndicatorNames;  // zs_ddot phi_ddot defl_f defl_r tire_load_f tire_load_r u_f u_r

/// The isolation of one actuator over a case: the non-none kind held longest.
struct IsolationSummary {
  IsolatedKind kind = IsolatedKind::None;
  double isolated_at_s = -1;  ///< first time that kind was isolated (< 0: never)
  double delay_s = -1;        ///< isolated_at_s - the first fault event on that actuator (< 0: none)
  double effectiveness = 1;   ///< loss: median of the estimated factor over the samples of that kind (to 1e-4)
  double stuck_force_n = 0;   ///< stuck: median of the estimated force over the samples of that kind (to 0.01 N)
  int changes = 0;            ///< number of kind changes over the case
};

struct CaseMetrics {
  std::map<std::string, double> rms;
  std::map<std::string, double> peak;
  ComfortMetrics comfort;             ///< ISO 2631-1 Wk on zs''
  FaultEstimationMetrics fault_front, fault_rear;
  double detection_delay_s = -1;      ///< < 0: not detected (or no fault)
  double compensation_on_fraction = 0;
  std::array<IsolationSummary, 2> isolation{};  ///< front, rear
  /// Samples whose command was clipped to the actuator's force or rate limit (front, rear).
  std::array<long, 2> limited_samples{};
};

struct CaseResult {
  SimCase sim_case;
  std::vector<SimRecord> records;  ///< empty for a recording streamed to disk without them
  std::size_t streamed_samples = 0;  ///< a streamed recording: its samples (records left empty)
  CaseMetrics metrics;
  long integrator_steps = 0;
  int status = 0;  ///< 0 ok, else the plant's failure flag (records hold the valid prefix)
  bool interrupted = false;  ///< stopped early on request (records and metrics cover what ran)
  /// The samples recorded: the records kept, or those of a streamed recording.
  std::size_t samples() const { return records.empty() ? streamed_samples : records.size(); }
};

/// Controller I and the observer as continuous systems integrated with the plant (the paper's
/// setting, continuous time mode). States xf = [xc (n: Controller I's order), s_hat (10)]:
///   xc' = Ac xc + Bc y,  s_hat' = (Aef - L Ce) s_hat + [Bef L] [u; y]
///   u = uN + uC,  uN = Cc xc + Dc y (0 passive),  uC = -w M f_hat (w: compensation weight)
/// output() and derivative(), called from the CVODE right-hand side, do not allocate.
class ContinuousLoop final : public ContinuousFeedback {
 public:
  /// Throws std::invalid_argument unless Controller I is n x n, n x kMeasurements, kInputs x n,
  /// kInputs x kMeasurements, M is kInputs x kFaults and L kAugmentedStates x kMeasurements, or
  /// if Controller I was given in discrete time (it has no continuous form to run).
  /// with_takeover: the design's single-actuator controllers are integrated too (their 2 x 12
  /// states, 2 x 14 behind an actuator lag, after Controller I's and the observer's), for
  /// isolation.stuck_response takeover.
  ContinuousLoop(const DesignResult& design, ControllerType type, bool with_takeover = false);
  /// [xc (n); observer (10, + 2 modelled actuator forces with an actuator lag); singles (takeover)].
  int states() const noexcept override { return order_ + obs_n_ + (takeover_ ? 2 * single_order_ : 0); }
  /// Index in the feedback state of the estimate f_hat_i [fault units].
  int f_hat_index(int i) const noexcept { return order_ + kStates + i; }
  /// The stuck force per actuator [N] the single-actuator controllers take (0: not stuck).
  void set_stuck_force(const std::array<double, 2>& force_n) noexcept { stuck_force_n_ = force_n; }
  void set_compensation_weight(double w) noexcept { weight_ = w; }
  /// Reconfigured law applied to the parts (nullptr: Controller II as the paper's).
  void set_reconfiguration(const Reconfiguration* r) noexcept { reconfiguration_ = r; }
  /// True when a setting the right-hand side reads (compensation weight, stuck forces, the
  /// reconfigured law) differs from the one at the last call (always at the first): the
  /// integration must restart here, the right-hand side jumps.
  bool settings_changed() noexcept;
  /// The two parts of the command for feedback state xf and measurement y.
  void parts(const double* xf, const double* y, Eigen::Vector2d& uN, Eigen::Vector2d& uC) const noexcept;
  void output(const double* xf, const double* y, double* u) const noexcept override;
  void derivative(const double* xf, const double* y, const double* u, double* dxf) const noexcept override;

 private:
  int order_ = 0;  // n
  int single_order_ = 0;  // order of each single-actuator controller (takeover only)
  Matrix Ac_;      // n x n
  Matrix Bc_;      // n x 4
  Matrix Cc_;      // 2 x n
  Eigen::Matrix<double, kInputs, kMeasurements> Dc_;
  Eigen::Matrix<double, kInputs, kFaults> M_;
  int obs_n_ = kAugmentedStates;  // + 2 with an actuator lag
  Matrix obs_A_;                  // obs_n_ x obs_n_
  Matrix obs_B_;                  // obs_n_ x (2 + 4)
  Matrix Lc_;                     // n x 2 anti-windup conditioning (empty: none)
  double force_limit_n_ = 3000.0;
  double within_limit(double u) const noexcept { return std::clamp(u, -force_limit_n_, force_limit_n_); }
  ControllerType type_;
  double weight_ = 0.0;
  const Reconfiguration* reconfiguration_ = nullptr;
  bool takeover_ = false;
  std::array<Controller, 2> single_;     // the design's single-actuator controllers (takeover_)
  std::array<double, 2> stuck_force_n_{};
  struct Settings {
    double weight;
    std::array<double, 2> stuck_force_n;
    Reconfiguration::Law law;
    bool operator==(const Settings& o) const noexcept {
      return weight == o.weight && stuck_force_n == o.stuck_force_n && law == o.law;
    }
  };
  std::optional<Settings> last_settings_;  // at the last settings_changed()
  /// The single-actuator controller of i: its input [y; stuck force of the other / M_jj].
  Eigen::Matrix<double, kMeasurements + 1, 1> single_input(int i, const double* y) const noexcept;
};

/// Runs one case. @throws InvalidSetting on inconsistent rates (check_rates) or a continuous run
/// asked for the wheelbase preview, std::invalid_argument
/// or ConfigError from building the road and the cores. If `stop` is
/// given it is read (relaxed) at every loop step: once true, the case ends there with
/// interrupted = true, its records and metrics covering the time simulated.
CaseResult run_case(const Scenario& scenario, const DesignResult& design, const SimCase& sim_case,
                    const std::atomic<bool>* stop = nullptr);

/// The metrics of records sampled at record_rate_hz, without the isolation summaries
/// (CaseMetricsAccumulator, case_metrics.hpp, computes both one record at a time).
CaseMetrics compute_metrics(const std::vector<SimRecord>& records, double record_rate_hz);
/// compute_metrics plus each actuator's isolation summary, its delay counted from the case's
/// first fault event on that actuator. What a case's report shows (aftc-sim and supervisor run).
CaseMetrics compute_case_metrics(const std::vector<SimRecord>& records, const Scenario& s, const SimCase& sim_case);

/// Steps of the loop and record intervals: rate and record rate must be integer multiples of
/// one another. @throws InvalidSetting (field record_rate_hz) if they are not.
void check_rates(double rate_hz, double record_rate_hz);

}  // namespace aftc
