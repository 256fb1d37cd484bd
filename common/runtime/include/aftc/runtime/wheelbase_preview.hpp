// The wheelbase preview at run time (beyond the paper; the design: aftc/design/wheelbase_preview.hpp):
// the front road height estimated every sample, held in a delay line, and fed forward to
// Controller I when the rear wheel is about to meet it. Pure; time injected; noexcept and
// allocation-free after construction.
//
//   per sample k (rate 1/T), before Controller I's command:
//     xe[k] = Ad xe[k-1] + Bd [force[k-1]; y[k-1]]   the estimator (force: the command applied
//                                   plus M f_hat, the observer's fault) [N]
//     z[k] = road_output xe[k]      front (and rear) road height estimates [m]; the front's into the line
//     N                             the line's length: the delay the rear road estimate shows
//                                   behind the front's (wheelbase_delay.hpp) once measured, else
//                                   ((a + b) / v) / T at the believed speed v; less the estimator's
//                                   delay (PreviewGains::estimator_delay_s)
//     W                             the delay's uncertainty: tracked_uncertainty N once measured,
//                                   else speed_uncertainty N
//     d_j                           the rear road velocity over sample j ahead: the front heights'
//                                   differences a wheelbase earlier, averaged twice over +- W
//                                   samples (a triangle of +- 2W: the rear road expected when the
//                                   delay lies anywhere in N +- W), divided by estimator_gain
//     u_p[k] = w sum_{j=0..min(N - 1 - 2W, H)} taps_j d_j   [N], H = horizon_s / T
//     Controller I's state is told w u_p[k] and the rear road velocity w d_0
// w in [0, 1] fades in over fade_in_s and out over fade_out_s. The preview is withheld (w -> 0)
// while: the speed is unknown or below min_speed_m_s, the rear road repeats the front's at the
// same time (no wheelbase track), the confidence is below its threshold, an actuator is stuck,
// the fault estimate is not valid, or Controller I is not running (passive).
// Confidence: c = 1 / (1 + eta / innovation_ref) in (0, 1], eta the innovation's energy
//   eta = lowpass_{window_s}( (1/4) sum_i (e_i / s_i)^2 ),  e = y[k] - C xe[k],
// s_i the design's sensor noise density n_i times sqrt(rate / 2) (that noise's RMS in the loop's
// band): near 1 while the estimator's model explains the measurements, falling when something
// it does not model (a sensor, a vehicle unlike the design's) disturbs it. It is withheld below
// confidence_threshold and again allowed above confidence_release (hysteresis).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "aftc/model/gains.hpp"
#include "aftc/model/halfcar_model.hpp"
#include "aftc/runtime/wheelbase_delay.hpp"

namespace aftc {

struct PreviewConfig {
  bool enabled = true;               ///< use the gains' preview (when they have one)
  double speed_m_s = 0;              ///< the speed the controller believes at the start (0: unknown)
  double min_speed_m_s = 2.0;        ///< withheld below; the delay line holds (a + b) / min_speed
  /// Relative error of the believed speed allowed for: the previewed road is averaged over the
  /// delay's range (1 +- speed_uncertainty) N, the expected rear road under that uncertainty.
  double speed_uncertainty = 0.1;
  /// Measure the delay from the road (wheelbase_delay.hpp): the rear road estimate's lag behind
  /// the front's, searched within +- search_range of the believed delay, correlation time
  /// constant delay_window_s, accepted at a normalised correlation >= min_correlation; then the
  /// previewed road is averaged only over +- tracked_uncertainty of it.
  bool track_delay = true;
  double search_range = 0.3;
  double delay_window_s = 2.0;
  double min_correlation = 0.5;
  double tracked_uncertainty = 0.01;
  /// eta at which the confidence is 1/2: 4, the innovation twice the design's sensor noise (the
  /// Kalman filter's own model gives eta about 1 with sensors that noisy; aftc's plant, 0.05-3
  /// with its sensor noise, an unmodelled 60 ms actuator lag or tyre lift-off on a 150 mm impact).
  double innovation_ref = 4.0;
  double confidence_threshold = 0.5; ///< withheld below
  double confidence_release = 0.6;   ///< allowed again above (>= threshold)
  double window_s = 0.2;             ///< time constant of the innovation energy [s]
  double fade_in_s = 0.2;            ///< w ramps 0 -> 1 over this [s] (0: steps)
  double fade_out_s = 0.02;          ///< and 1 -> 0 when withheld (quickly: the preview is wrong then)
};
/// @throws InvalidSetting naming the field and the rule broken.
void validate_preview_config(const PreviewConfig& c);

enum class PreviewState { Off, Active, NoSpeed, LowConfidence, Stuck, NoEstimate, Passive, NotDelayed };
/// off | active | no_speed | low_confidence | stuck | no_estimate | passive | not_delayed (the rear
/// road repeats the front at the same time, not a wheelbase later: no track to preview)
const char* to_string(PreviewState s);

class WheelbasePreview {
 public:
  /// Throws std::invalid_argument for a bad rate or gains without a preview, InvalidSetting for
  /// a bad config.
  WheelbasePreview(const LoopGains& gains, const PreviewConfig& config, double rate_hz);
  void reset() noexcept;
  /// The speed the controller believes [m/s] (live; non-finite or <= 0: unknown).
  void set_speed(double speed_m_s) noexcept;
  double speed() const noexcept { return speed_m_s_; }
  void set_enabled(bool on) noexcept { config_.enabled = on; }
  bool enabled() const noexcept { return config_.enabled; }

  /// One sample: the estimator advanced on the last sample's force [N] and y (skipped on the
  /// first sample), the confidence on y[k], the gate from the conditions `allowed` reports
  /// (PreviewState::Active if none withholds it), and the previewed command.
  void step(const std::array<double, kInputs>& last_force, const std::array<double, kMeasurements>& last_y,
            bool has_last, const std::array<double, kMeasurements>& y, PreviewState allowed) noexcept;
  /// The previewed command w u_p [N] of this sample.
  const Eigen::Vector2d& command() const noexcept { return command_; }
  /// Controller I's known inputs this sample: [w u_p (2); w zrr'] through its sampled Ac.
  const Eigen::Matrix<double, Eigen::Dynamic, 3>& known() const noexcept { return known_; }
  const Eigen::Vector3d& known_input() const noexcept { return known_in_; }
  double weight() const noexcept { return weight_; }
  double confidence() const noexcept { return confidence_; }
  PreviewState state() const noexcept { return state_; }
  double front_road_height() const noexcept { return road_now_; }  ///< z[k] [m]
  int delay_samples() const noexcept { return used_delay_; }           ///< N used (0: none)
  /// The speed the measured delay shows [m/s] (0: not measured).
  double measured_speed() const noexcept { return measured_speed_m_s_; }

 private:
  /// The estimator advanced, the new heights into the line and the tracker.
  void advance(const std::array<double, kInputs>& last_force, const std::array<double, kMeasurements>& last_y,
               bool has_last) noexcept;
  void update_confidence(const std::array<double, kMeasurements>& y) noexcept;
  /// N and W of this sample: the measured delay, or the believed speed's.
  void choose_delay() noexcept;
  /// w u_p and the known inputs from the line (N, W chosen).
  void feed_forward() noexcept;

  PreviewConfig config_;
  double rate_hz_;
  PreviewGains preview_;          // the gains' (wheelbase, estimator delay and gain)
  double height_scale_ = 1;       // 1 / estimator_gain
  Matrix Ad_, Bd_, C_;             // estimator
  Matrix road_output_;             // 2 x ne: front, rear road height
  WheelbaseDelayTracker tracker_;
  double rear_now_ = 0;
  int used_delay_ = 0, used_smoothing_ = 0;
  bool same_time_ = false;
  double measured_speed_m_s_ = 0;
  Matrix taps_;                    // 2 x (H + 1)
  Eigen::Matrix<double, Eigen::Dynamic, 3> known_;
  Eigen::VectorXd xe_, xe_next_, in_;
  std::array<double, kMeasurements> noise_rms_{};
  std::vector<double> line_;       // ring of front road heights [m]
  std::vector<double> sums_;       // scratch: running sums of the once averaged velocities
  long head_ = 0;                  // index of d[k] in line_
  long filled_ = 0;                // samples pushed since the reset
  double speed_m_s_ = 0;
  int delay_ = 0;                  // N of the believed speed
  int smoothing_ = 0;              // W = round(speed_uncertainty N)
  double eta_ = 0, eta_alpha_ = 1;
  double confidence_ = 1;
  bool confident_ = true;
  double weight_ = 0, fade_in_step_ = 1, fade_out_step_ = 1;
  double road_now_ = 0;
  PreviewState state_ = PreviewState::Off;
  Eigen::Vector2d command_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d known_in_ = Eigen::Vector3d::Zero();
};

}  // namespace aftc
