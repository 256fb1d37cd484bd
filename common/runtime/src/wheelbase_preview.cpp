#include "aftc/runtime/wheelbase_preview.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "aftc/config/config_error.hpp"
#include "aftc/model/sampled_gains.hpp"

namespace aftc {

void validate_preview_config(const PreviewConfig& c) {
  const auto finite_ge = [](double v, double lo) { return std::isfinite(v) && v >= lo; };
  if (!finite_ge(c.speed_m_s, 0)) throw InvalidSetting("speed_m_s", "must be >= 0 (0: unknown)");
  if (!(c.min_speed_m_s > 0) || !std::isfinite(c.min_speed_m_s)) throw InvalidSetting("min_speed_m_s", "must be > 0");
  if (!(c.innovation_ref > 0) || !std::isfinite(c.innovation_ref)) throw InvalidSetting("innovation_ref", "must be > 0");
  if (!(c.confidence_threshold >= 0 && c.confidence_threshold < 1)) {
    throw InvalidSetting("confidence_threshold", "must be in [0, 1)");
  }
  if (!(c.confidence_release >= c.confidence_threshold && c.confidence_release <= 1)) {
    throw InvalidSetting("confidence_release", "must be in [confidence_threshold, 1]");
  }
  if (!(c.speed_uncertainty >= 0 && c.speed_uncertainty <= 0.5)) {
    throw InvalidSetting("speed_uncertainty", "must be in [0, 0.5]");
  }
  if (!(c.search_range > 0 && c.search_range <= 0.5)) throw InvalidSetting("search_range", "must be in (0, 0.5]");
  if (!(c.delay_window_s > 0) || !std::isfinite(c.delay_window_s)) throw InvalidSetting("delay_window_s", "must be > 0");
  if (!(c.min_correlation > 0 && c.min_correlation < 1)) throw InvalidSetting("min_correlation", "must be in (0, 1)");
  if (!(c.tracked_uncertainty >= 0 && c.tracked_uncertainty <= c.speed_uncertainty + 1e-12)) {
    throw InvalidSetting("tracked_uncertainty", "must be in [0, speed_uncertainty]");
  }
  if (!(c.window_s > 0) || !std::isfinite(c.window_s)) throw InvalidSetting("window_s", "must be > 0");
  if (!finite_ge(c.fade_in_s, 0)) throw InvalidSetting("fade_in_s", "must be >= 0");
  if (!finite_ge(c.fade_out_s, 0)) throw InvalidSetting("fade_out_s", "must be >= 0");
}

const char* to_string(PreviewState s) {
  switch (s) {
    case PreviewState::Active: return "active";
    case PreviewState::NoSpeed: return "no_speed";
    case PreviewState::LowConfidence: return "low_confidence";
    case PreviewState::Stuck: return "stuck";
    case PreviewState::NoEstimate: return "no_estimate";
    case PreviewState::Passive: return "passive";
    case PreviewState::NotDelayed: return "not_delayed";
    case PreviewState::Off: break;
  }
  return "off";
}

namespace {
/// The longest delay line the preview needs at its slowest speed [samples].
int longest_lag(const LoopGains& gains, const PreviewConfig& c, double rate_hz) {
  validate_preview_config(c);
  const double widest = 1 + std::max(2 * c.speed_uncertainty, c.search_range);
  return static_cast<int>(std::ceil(gains.preview.wheelbase_m / c.min_speed_m_s * rate_hz * widest)) + 2;
}
}  // namespace

WheelbasePreview::WheelbasePreview(const LoopGains& gains, const PreviewConfig& config, double rate_hz)
    : config_(config), rate_hz_(rate_hz), preview_(gains.preview),
      tracker_(longest_lag(gains, config, rate_hz), config.delay_window_s, rate_hz) {
  const SampledPreview p = sampled_preview(gains, rate_hz);
  Ad_ = p.estimator.Ad;
  Bd_ = p.estimator.Bd;
  C_ = p.estimator.C;
  road_output_ = p.road_output;
  taps_ = p.taps;
  known_ = p.known;
  xe_ = Eigen::VectorXd::Zero(Ad_.rows());
  xe_next_ = xe_;
  in_ = Eigen::VectorXd::Zero(Bd_.cols());
  const auto& n = gains.config.design.controller.iso.sensor_noise_density;
  for (int i = 0; i < kMeasurements; ++i) noise_rms_[i] = n[i] * std::sqrt(rate_hz / 2);
  line_.assign(static_cast<std::size_t>(longest_lag(gains, config, rate_hz)), 0.0);
  sums_.assign(line_.size() + 2, 0.0);
  height_scale_ = 1.0 / preview_.estimator_gain;
  eta_alpha_ = 1.0 - std::exp(-1.0 / (config.window_s * rate_hz));
  fade_in_step_ = config.fade_in_s > 0 ? 1.0 / (config.fade_in_s * rate_hz) : 1.0;
  fade_out_step_ = config.fade_out_s > 0 ? 1.0 / (config.fade_out_s * rate_hz) : 1.0;
  set_speed(config.speed_m_s);
}

void WheelbasePreview::reset() noexcept {
  xe_.setZero();
  std::fill(line_.begin(), line_.end(), 0.0);
  tracker_.reset();
  head_ = 0;
  filled_ = 0;
  eta_ = 0;
  confidence_ = 1;
  confident_ = true;
  weight_ = 0;
  road_now_ = rear_now_ = 0;
  used_delay_ = used_smoothing_ = 0;
  same_time_ = false;
  measured_speed_m_s_ = 0;
  command_.setZero();
  known_in_.setZero();
  state_ = PreviewState::Off;
}

void WheelbasePreview::set_speed(double v) noexcept {
  speed_m_s_ = std::isfinite(v) && v > 0 ? v : 0;
  const bool usable = speed_m_s_ >= config_.min_speed_m_s;
  delay_ = usable ? preview_delay_samples(preview_, speed_m_s_, rate_hz_) : 0;
  smoothing_ = static_cast<int>(std::lround(config_.speed_uncertainty * delay_));
  if (delay_ + 2 * smoothing_ + 1 >= static_cast<int>(line_.size())) delay_ = smoothing_ = 0;
  // The tracker searches the estimates' lag: the wheelbase's time (both estimates lag alike).
  const double lag = usable ? preview_.wheelbase_m / speed_m_s_ * rate_hz_ : 0;
  if (lag > 0) {
    tracker_.set_window(static_cast<int>(std::floor(lag * (1 - config_.search_range))),
                        static_cast<int>(std::ceil(lag * (1 + config_.search_range))));
  } else {
    tracker_.set_window(1, 0);
  }
}

void WheelbasePreview::advance(const std::array<double, kInputs>& last_force,
                               const std::array<double, kMeasurements>& last_y, bool has_last) noexcept {
  if (has_last) {
    for (int i = 0; i < kInputs; ++i) in_(i) = last_force[i];
    for (int i = 0; i < kMeasurements; ++i) in_(kInputs + i) = last_y[i];
    xe_next_.noalias() = Ad_ * xe_;
    xe_next_.noalias() += Bd_ * in_;
    xe_.swap(xe_next_);
  }
  const double front = road_output_.row(0).dot(xe_), rear = road_output_.row(1).dot(xe_);
  if (config_.track_delay && filled_ > 0) tracker_.update((front - road_now_) * rate_hz_, (rear - rear_now_) * rate_hz_);
  road_now_ = front;
  rear_now_ = rear;
  head_ = (head_ + 1) % static_cast<long>(line_.size());
  line_[head_] = road_now_;
  ++filled_;
}

void WheelbasePreview::update_confidence(const std::array<double, kMeasurements>& y) noexcept {
  double energy = 0;
  for (int i = 0; i < kMeasurements; ++i) {
    const double e = (y[i] - C_.row(i).dot(xe_)) / noise_rms_[i];
    energy += e * e;
  }
  eta_ += eta_alpha_ * (energy / kMeasurements - eta_);
  confidence_ = 1.0 / (1.0 + eta_ / config_.innovation_ref);
  if (confident_ && confidence_ < config_.confidence_threshold) confident_ = false;
  if (!confident_ && confidence_ > config_.confidence_release) confident_ = true;
}

void WheelbasePreview::choose_delay() noexcept {
  used_delay_ = delay_;
  used_smoothing_ = smoothing_;
  measured_speed_m_s_ = 0;
  same_time_ = false;
  if (!config_.track_delay || delay_ == 0) return;
  const DelayEstimate e = tracker_.estimate(config_.min_correlation);
  same_time_ = e.same_time;
  if (!e.found) return;
  measured_speed_m_s_ = preview_.wheelbase_m * rate_hz_ / e.lag;
  const int N = static_cast<int>(std::lround(e.lag - preview_.estimator_delay_s * rate_hz_));
  const int W = static_cast<int>(std::lround(config_.tracked_uncertainty * N));
  if (N > 0 && N + 2 * W + 1 < static_cast<int>(line_.size())) {
    used_delay_ = N;
    used_smoothing_ = W;
  }
}

void WheelbasePreview::step(const std::array<double, kInputs>& last_force, const std::array<double, kMeasurements>& last_y,
                            bool has_last, const std::array<double, kMeasurements>& y, PreviewState allowed) noexcept {
  advance(last_force, last_y, has_last);
  update_confidence(y);
  choose_delay();
  const int N = used_delay_;
  if (!config_.enabled) {
    state_ = PreviewState::Off;
  } else if (allowed != PreviewState::Active) {
    state_ = allowed;
  } else if (N == 0 || filled_ <= N + 2 * used_smoothing_) {
    state_ = PreviewState::NoSpeed;  // no speed, or the line does not reach back a wheelbase yet
  } else if (same_time_) {
    state_ = PreviewState::NotDelayed;
  } else if (!confident_) {
    state_ = PreviewState::LowConfidence;
  } else {
    state_ = PreviewState::Active;
  }
  weight_ = state_ == PreviewState::Active ? std::min(1.0, weight_ + fade_in_step_)
                                           : std::max(0.0, weight_ - fade_out_step_);
  command_.setZero();
  known_in_.setZero();
  if (weight_ > 0 && N >= 2 + 2 * used_smoothing_) feed_forward();
}

void WheelbasePreview::feed_forward() noexcept {
  // The rear road velocity over sample j ahead: the difference of the front heights a wheelbase
  // earlier, averaged twice over the delay's uncertainty (+- W samples: a triangle of +- 2W).
  const long size = static_cast<long>(line_.size());
  const int N = used_delay_, W = used_smoothing_;
  const int J = std::min<int>(N - 1 - 2 * W, static_cast<int>(taps_.cols()) - 1);
  const long oldest = (head_ - N + size) % size;  // z[k - N]: the road the rear meets now
  const double scale = height_scale_ * rate_hz_ / (2 * W + 1);
  // once averaged velocities v1[i] = (z[oldest + i + 1 + W] - z[oldest + i - W]) scale, i = -W .. J + W,
  // and their running sums: the twice averaged velocity of sample j is (S[j + 2W + 1] - S[j]) / (2W + 1).
  const int count = J + 2 * W + 1;
  sums_[0] = 0;
  for (int i = 0; i < count; ++i) {
    const long at = oldest + (i - W);
    sums_[i + 1] = sums_[i] + (line_[(at + 1 + W + size) % size] - line_[(at - W + 2 * size) % size]) * scale;
  }
  const auto velocity = [&](int j) { return (sums_[j + 2 * W + 1] - sums_[j]) / (2 * W + 1); };
  for (int j = 0; j <= J; ++j) command_.noalias() += taps_.col(j) * velocity(j);
  command_ *= weight_;
  known_in_ << command_(0), command_(1), weight_ * velocity(0);
}

}  // namespace aftc
