#include "aftc/runtime/controller_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "aftc/model/discretize.hpp"
#include "aftc/model/state_space.hpp"

namespace aftc {

const char* to_string(ControllerType c) {
  switch (c) {
    case ControllerType::Passive: return "passive";
    case ControllerType::I: return "I";
    case ControllerType::II: return "II";
  }
  return "?";
}
const char* to_string(CompensationMode m) {
  switch (m) {
    case CompensationMode::Auto: return "auto";
    case CompensationMode::On: return "on";
    case CompensationMode::Off: return "off";
  }
  return "?";
}
std::optional<ControllerType> parse_controller_type(const std::string& s) {
  if (s == "passive") return ControllerType::Passive;
  if (s == "I") return ControllerType::I;
  if (s == "II") return ControllerType::II;
  return std::nullopt;
}
std::optional<CompensationMode> parse_compensation_mode(const std::string& s) {
  if (s == "auto") return CompensationMode::Auto;
  if (s == "on") return CompensationMode::On;
  if (s == "off") return CompensationMode::Off;
  return std::nullopt;
}

void validate_diagnosis_config(const DiagnosisConfig& c) {
  if (c.signal != "f_hat" && c.signal != "residual") throw InvalidSetting("signal", "must be f_hat or residual");
  if (!(c.on_threshold > 0) || !std::isfinite(c.on_threshold)) throw InvalidSetting("on_threshold", "must be > 0");
  if (!(c.off_threshold >= 0) || !(c.off_threshold < c.on_threshold)) {
    throw InvalidSetting("off_threshold", "must be >= 0 and below on_threshold");
  }
  if (c.confirm_samples < 1 || c.confirm_samples > 100000) throw InvalidSetting("confirm_samples", "must be in 1..100000");
  if (!(c.release_s >= 0) || !std::isfinite(c.release_s)) throw InvalidSetting("release_s", "must be >= 0");
  if (!(c.fade_s >= 0) || !std::isfinite(c.fade_s)) throw InvalidSetting("fade_s", "must be >= 0");
}

FaultDiagnosis::FaultDiagnosis(const DiagnosisConfig& config, double rate_hz) : config_(config) {
  validate_diagnosis_config(config);
  if (!(rate_hz > 0)) throw std::invalid_argument("diagnosis: rate must be > 0 Hz");
  use_residual_ = config.signal == "residual";
  release_samples_ = std::max(1, static_cast<int>(std::lround(config.release_s * rate_hz)));
}

void FaultDiagnosis::reset() noexcept {
  above_ = below_ = 0;
  detected_ = false;
}

bool FaultDiagnosis::update(double magnitude) noexcept {
  if (!detected_) {
    above_ = magnitude > config_.on_threshold ? above_ + 1 : 0;
    if (above_ >= config_.confirm_samples) {
      detected_ = true;
      below_ = 0;
    }
  } else {
    below_ = magnitude < config_.off_threshold ? below_ + 1 : 0;
    if (below_ >= release_samples_) {
      detected_ = false;
      above_ = 0;
    }
  }
  return detected_;
}

CompensationSwitch::CompensationSwitch(const DiagnosisConfig& config, double rate_hz, ControllerType type,
                                       CompensationMode mode)
    : diagnosis_(config, rate_hz), type_(type), mode_(mode) {
  fade_per_step_ = config.fade_s > 0 ? 1.0 / (config.fade_s * rate_hz) : 1.0;
}

void CompensationSwitch::reset() noexcept {
  diagnosis_.reset();
  weight_ = 0.0;
  requested_ = false;
}

double CompensationSwitch::update(double magnitude, bool estimate_valid) noexcept {
  const bool detected = diagnosis_.update(estimate_valid ? magnitude : 0.0);
  requested_ = type_ == ControllerType::II && estimate_valid &&
               (mode_ == CompensationMode::On || (mode_ == CompensationMode::Auto && detected));
  weight_ = requested_ ? std::min(1.0, weight_ + fade_per_step_) : std::max(0.0, weight_ - fade_per_step_);
  if (!estimate_valid) weight_ = 0.0;  // never compensate with an unusable estimate
  return weight_;
}

Reconfiguration::Reconfiguration(const IsolationConfig& config, double rate_hz) : config_(config) {
  validate_isolation_config(config);
  return_per_step_ = config.return_fade_s > 0 ? 1.0 / (config.return_fade_s * rate_hz) : 1.0;
  settle_samples_ = std::lround(config.settle_s * rate_hz);
  hold_alpha_ = 1.0 / (config.stuck_hold_s * rate_hz + 1.0);
  probe_phase_step_ = 2 * M_PI * config.stuck_probe_hz / rate_hz;
}

void Reconfiguration::reset() noexcept {
  gate_ = {1, 1};
  settle_ = {0, 0};
  after_other_stuck_ = {0, 0};
  was_stuck_ = {false, false};
  weight_ = {0, 0};
  divisor_ = {1, 1};
  takeover_ = {0, 0};
  hold_ = {false, false};
  hold_force_ = {0, 0};
  lowpass_ = {0, 0};
  probe_samples_ = {0, 0};
  probe_ = {0, 0};
  frozen_ = {false, false};
  frozen_uC_ = {0, 0};
}

void Reconfiguration::update(const IsolationState& front, const IsolationState& rear,
                              const std::array<double, 2>& uN_prev, const std::array<double, 2>& uC_now) noexcept {
  const IsolationState* st[2] = {&front, &rear};
  const bool any_stuck = front.kind == IsolatedKind::Stuck || rear.kind == IsolatedKind::Stuck;
  // The sample an actuator is isolated stuck, the other's estimate and isolation still hold the
  // transient of the stuck gap (Controller II compensated it as additive until now, and the
  // command's step to the stuck force moves it again): the other is not compensated for settle_s.
  const bool became_stuck[2] = {front.kind == IsolatedKind::Stuck && !was_stuck_[0],
                                rear.kind == IsolatedKind::Stuck && !was_stuck_[1]};
  for (int i = 0; i < 2; ++i) {
    if (became_stuck[1 - i]) {
      after_other_stuck_[i] = settle_samples_;
      if (gate_[i] > 0 && !frozen_[i]) frozen_[i] = true, frozen_uC_[i] = uC_now[i];
    }
    const IsolatedKind k = st[i]->kind;
    const bool rescale = k == IsolatedKind::Loss && config_.loss_response == LossResponse::Rescale;
    // While an actuator is stuck, a healthy one is not compensated, nor a freed one settling.
    const bool is_stuck = k == IsolatedKind::Stuck;
    if (was_stuck_[i] && !is_stuck) settle_[i] = settle_samples_;
    was_stuck_[i] = is_stuck;
    const bool off = is_stuck || after_other_stuck_[i] > 0 ||
                     ((any_stuck || settle_[i] > 0) && k == IsolatedKind::None);
    if (after_other_stuck_[i] > 0) --after_other_stuck_[i];
    if (settle_[i] > 0) --settle_[i];
    // The stuck hold: from the sample it is isolated stuck, the command holds the stuck force
    // plus Controller I's fast part (its low-pass starts at the last uN: no jump), so that the
    // release steps by that fast part only and the isolator still sees the command move.
    if (is_stuck && !hold_[i]) {
      hold_[i] = true;
      lowpass_[i] = uN_prev[i];
      probe_samples_[i] = 0;
    } else if (hold_[i]) {
      lowpass_[i] += hold_alpha_ * (uN_prev[i] - lowpass_[i]);
    }
    if (is_stuck) hold_force_[i] = st[i]->stuck_force_n;
    gate_[i] = off ? std::max(0.0, gate_[i] - return_per_step_) : std::min(1.0, gate_[i] + return_per_step_);
    if (!off || gate_[i] == 0) frozen_[i] = false, frozen_uC_[i] = 0;  // frozen only while fading out
    if (k == IsolatedKind::Stuck || rescale) {
      weight_[i] = 1.0;
      divisor_[i] = rescale ? std::max(config_.min_effectiveness, st[i]->effectiveness) : 1.0;
      if (rescale) hold_[i] = false;
    } else if (weight_[i] > 0) {
      weight_[i] = std::max(0.0, weight_[i] - return_per_step_);  // bumpless return
    }
    if (weight_[i] == 0) hold_[i] = false;
    probe_[i] = hold_[i] ? config_.stuck_probe_n * std::sin(probe_phase_step_ * static_cast<double>(++probe_samples_[i])) : 0.0;
    const bool other_stuck = st[1 - i]->kind == IsolatedKind::Stuck;
    takeover_[i] = other_stuck && takeover_available_[i] ? std::min(1.0, takeover_[i] + return_per_step_)
                                                         : std::max(0.0, takeover_[i] - return_per_step_);
  }
}

Reconfiguration::Law Reconfiguration::law() const noexcept {
  Law l{weight_, gate_, divisor_, hold_force_, lowpass_, probe_, takeover_, frozen_uC_, hold_, frozen_};
  for (int i = 0; i < 2; ++i) {
    const bool unchanged = weight_[i] == 0 && gate_[i] == 1.0;  // apply(): Controller II bit for bit
    if (unchanged) l.divisor[i] = 1.0, l.hold[i] = false;
    if (unchanged || !hold_[i]) l.hold_force[i] = l.lowpass[i] = l.probe[i] = 0.0;
  }
  return l;
}

void Reconfiguration::apply(const double* uN, const double* uC, double* u, double* uC_used) const noexcept {
  for (int i = 0; i < 2; ++i) {
    const double r = weight_[i];
    if (r == 0 && gate_[i] == 1.0) {  // Controller II unchanged (bit for bit)
      u[i] = uN[i] + uC[i];
      uC_used[i] = uC[i];
      continue;
    }
    const double compensation = frozen_[i] ? frozen_uC_[i] : uC[i];
    if (compensation == 0.0 && divisor_[i] == 1.0 && !hold_[i]) {  // nothing to compensate, rescale or hold: u is uN
      u[i] = uN[i];
      uC_used[i] = 0.0;
      continue;
    }
    const double nominal = uN[i] + gate_[i] * compensation;
    const double law = hold_[i] ? hold_force_[i] + uN[i] - lowpass_[i] + probe_[i] : uN[i] / divisor_[i];
    u[i] = r > 0 ? (1 - r) * nominal + r * law : nominal;
    uC_used[i] = u[i] - uN[i];
  }
}

ControllerCore::ControllerCore(const LoopGains& design, double rate_hz, const DiagnosisConfig& diagnosis,
                               ControllerType type, CompensationMode mode, const IsolationConfig& isolation,
                               const PreviewConfig& preview)
    : switch_(diagnosis, rate_hz, type, mode), isolation_(design, isolation, rate_hz), single_(design, rate_hz),
      reconfigure_(isolation.enabled) {
  if (design.preview.given()) preview_.emplace(design, preview, rate_hz);
  const bool takeover = takes_over(isolation, design);
  if (takeover && !(single_.available(0) && single_.available(1))) {
    throw std::invalid_argument(
        "isolation.stuck_response takeover needs the single-actuator controllers in the gains (aftc-design writes "
        "them for its own designs; a gains file without the single_actuator section has none)");
  }
  for (int i = 0; i < kInputs; ++i) isolation_.enable_takeover(i, takeover);
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("controller: rate must be > 0 Hz");
  const DiscreteStateSpace k = sampled_controller(design, rate_hz);
  const Eigen::Index n = k.Ad.rows();
  if (k.Ad.cols() != n || k.Bd.rows() != n || k.Bd.cols() != kMeasurements || k.C.rows() != kInputs ||
      k.C.cols() != n || k.D.rows() != kInputs || k.D.cols() != kMeasurements) {
    throw std::invalid_argument("controller: Controller I must be n x n, n x 4, 2 x n and 2 x 4");
  }
  Ad_ = k.Ad;
  Bd_ = k.Bd;
  C_ = k.C;
  D_ = k.D;
  M_ = design.M;
  const ActuatorParams& act = design.config.actuator;
  force_limit_n_ = act.force_limit_n;
  rate_step_n_ = act.rate_limit_n_per_s / rate_hz;
  if (design.K_conditioning.size() > 0) {
    if (design.K_conditioning.rows() != design.K.Ac.rows() || design.K_conditioning.cols() != kInputs) {
      throw std::invalid_argument("controller: the anti-windup gain must be n x 2");
    }
    // Gd = int_0^T exp(Ac s) ds Lc (the ZOH of the correction). The conditioned loop
    // Ad - Gd C must be stable at this rate: the gain is halved until it is.
    Matrix G = discretize_zoh(StateSpace{design.K.Ac, design.K_conditioning, design.K.Cc,
                                         Matrix::Zero(kInputs, kInputs)}, 1.0 / rate_hz).Bd;
    for (int halvings = 0; halvings < 30; ++halvings, G *= 0.5) {
      if (eigenvalues(Ad_ - G * C_).cwiseAbs().maxCoeff() < 1.0) {
        Gd_ = G;
        break;
      }
    }
  }
  xc_ = Eigen::VectorXd::Zero(n);
  xc_next_ = Eigen::VectorXd::Zero(n);
}

void ControllerCore::reset() noexcept {
  xc_.setZero();
  limited_samples_ = {0, 0};
  switch_.reset();
  isolation_.reset();
  single_.reset();
  if (preview_) preview_->reset();
  last_y_ = {};
  last_f_hat_ = {};
  has_last_command_ = false;
}

void ControllerCore::apply_preview(const ControllerInput& in, Eigen::Vector2d& uN, ControllerOutput& out) noexcept {
  if (!preview_) return;
  PreviewState allowed = PreviewState::Active;
  if (switch_.type() == ControllerType::Passive) allowed = PreviewState::Passive;
  if (!in.estimate_valid) allowed = PreviewState::NoEstimate;
  for (int i = 0; i < kInputs; ++i) {
    if (isolation_.state(i).kind == IsolatedKind::Stuck) allowed = PreviewState::Stuck;
  }
  // The force applied over the last period: the command and the fault the observer estimates.
  std::array<double, kInputs> force = in.u_applied_known ? in.u_applied_prev : last_u_;
  for (int i = 0; i < kInputs; ++i) force[i] += M_(i, i) * last_f_hat_[i];
  preview_->step(force, last_y_, has_last_command_, in.y, allowed);
  last_y_ = in.y;
  last_f_hat_ = in.estimate_valid ? in.f_hat : std::array<double, kFaults>{};
  const Eigen::Vector2d& up = preview_->command();
  uN += up;
  if (preview_->weight() > 0) xc_next_.noalias() += preview_->known() * preview_->known_input();
  out.preview = {up(0), up(1)};
  out.preview_weight = preview_->weight();
  out.preview_confidence = preview_->confidence();
  out.preview_state = preview_->state();
  out.road_height_front = preview_->front_road_height();
  out.preview_speed_measured = preview_->measured_speed();
}

double ControllerCore::within_limits(int i, double u) const noexcept {
  u = std::clamp(u, -force_limit_n_, force_limit_n_);
  if (rate_step_n_ > 0 && has_last_command_) u = std::clamp(u, last_u_[i] - rate_step_n_, last_u_[i] + rate_step_n_);
  return u;
}

void ControllerCore::limit_command(ControllerOutput& out) noexcept {
  for (int i = 0; i < kInputs; ++i) {
    const double u = within_limits(i, out.u[i]);
    out.limited[i] = u != out.u[i];
    if (out.limited[i]) {
      ++limited_samples_[i];
      out.u[i] = u;
    }
  }
}

void ControllerCore::condition(const std::array<double, kInputs>& u_unlimited, const ControllerOutput& out) noexcept {
  if (Gd_.size() == 0) return;
  bool active = false;
  for (int i = 0; i < kInputs; ++i) {
    const double total_cut = out.u[i] - u_unlimited[i];  // exactly zero while nothing is limited
    if (total_cut == 0.0) {
      condition_in_(i) = 0.0;
      continue;
    }
    condition_in_(i) = controller_i_deficit(total_cut, within_limits(i, out.uN[i]) - out.uN[i]);
    active = active || condition_in_(i) != 0.0;
  }
  if (active) xc_next_.noalias() += Gd_ * condition_in_;
}

void ControllerCore::reconfigure_command(const std::array<double, kInputs>& u_single, Eigen::Vector2d& uN_used,
                                         const Eigen::Vector2d& uC, ControllerOutput& out) noexcept {
  const Reconfiguration& reconfiguration = isolation_.reconfiguration();
  for (int i = 0; i < kInputs; ++i) {
    const double s = reconfiguration.takeover(i);
    out.takeover[i] = s;
    if (s > 0) {
      uN_used(i) = (1 - s) * uN_used(i) + s * u_single[i];
      out.uN[i] = uN_used(i);
      out.u[i] = uN_used(i) + uC(i);
    }
  }
  const double uN_arr[2] = {uN_used(0), uN_used(1)}, uC_arr[2] = {uC(0), uC(1)};
  reconfiguration.apply(uN_arr, uC_arr, out.u.data(), out.uC.data());
  for (int i = 0; i < kInputs; ++i) out.reconfigured[i] = reconfiguration.weight(i);
}

Status ControllerCore::step(const ControllerInput& in, double t_s, ControllerOutput& out) noexcept {
  const Eigen::Map<const Eigen::Matrix<double, kMeasurements, 1>> y(in.y.data());
  const Eigen::Map<const Eigen::Matrix<double, kFaults, 1>> f_hat(in.f_hat.data());
  if (!y.allFinite() || (in.estimate_valid && (!f_hat.allFinite() || !std::isfinite(in.residual_norm)))) {
    return Status::InvalidInput("measurement or estimate is not finite");
  }
  if (in.u_applied_known && !(std::isfinite(in.u_applied_prev[0]) && std::isfinite(in.u_applied_prev[1]))) {
    return Status::InvalidInput("applied command is not finite");
  }
  if (has_last_command_) isolation_.advance(in.u_applied_known ? in.u_applied_prev : last_u_, last_uN_);
  Eigen::Vector2d uN;  // no temporaries: the real-time path does not allocate
  uN.noalias() = C_ * xc_;
  uN.noalias() += D_ * y;
  xc_next_.noalias() = Ad_ * xc_;
  xc_next_.noalias() += Bd_ * y;

  const double magnitude = !in.estimate_valid ? 0.0
                           : switch_.uses_residual() ? in.residual_norm
                                                     : f_hat.cwiseAbs().maxCoeff();
  const double weight = switch_.update(magnitude, in.estimate_valid);
  const Eigen::Vector2d uC = weight > 0 ? Eigen::Vector2d(-weight * (M_ * f_hat)) : Eigen::Vector2d::Zero();
  const bool reconfigures = switch_.type() == ControllerType::II && reconfigure_;
  isolation_.isolate(in.f_hat, in.estimate_valid, t_s, reconfigures, {uC(0), uC(1)});
  apply_preview(in, uN, out);
  Eigen::Vector2d uN_used = switch_.type() == ControllerType::Passive ? Eigen::Vector2d::Zero() : uN;
  if (in.estimate_valid) out.command_seen = isolation_.command_seen();
  for (int i = 0; i < kInputs; ++i) {
    out.uN[i] = uN_used(i);
    out.uC[i] = uC(i);
    out.u[i] = uN_used(i) + uC(i);
    out.isolation[i] = isolation_.state(i);
    out.reconfigured[i] = 0;
    out.takeover[i] = 0;
  }
  // The single-actuator controllers follow y every sample; the other's stuck force is known once isolated.
  std::array<double, kInputs> u_single{};
  single_.step(in.y, isolation_.stuck_forces(), u_single);
  if (reconfigures) reconfigure_command(u_single, uN_used, uC, out);
  const std::array<double, kInputs> u_unlimited = out.u;
  limit_command(out);
  if (switch_.type() != ControllerType::Passive) condition(u_unlimited, out);
  xc_.swap(xc_next_);
  last_u_ = out.u;
  last_uN_ = out.uN;
  has_last_command_ = true;
  out.compensation_on = switch_.requested();
  out.compensation_weight = weight;
  out.fault_detected = switch_.detected();
  return Status::Ok();
}

}  // namespace aftc
