#include "aftc/runtime/controller_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

ControllerCore::ControllerCore(const LoopGains& design, double rate_hz, const DiagnosisConfig& diagnosis,
                               ControllerType type, CompensationMode mode)
    : switch_(diagnosis, rate_hz, type, mode) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("controller: rate must be > 0 Hz");
  if (design.K.Ac.rows() != kOrder) throw std::invalid_argument("controller: Controller I must have 12 states");
  const DiscreteStateSpace k = sampled_controller(design.K, rate_hz);
  Ad_ = k.Ad;
  Bd_ = k.Bd;
  C_ = k.C;
  D_ = k.D;
  M_ = design.M;
  xc_.setZero();
  xc_next_.setZero();
}

void ControllerCore::reset() noexcept {
  xc_.setZero();
  switch_.reset();
}

Status ControllerCore::step(const ControllerInput& in, double /*t_s*/, ControllerOutput& out) noexcept {
  const Eigen::Map<const Eigen::Matrix<double, kMeasurements, 1>> y(in.y.data());
  const Eigen::Map<const Eigen::Matrix<double, kFaults, 1>> f_hat(in.f_hat.data());
  if (!y.allFinite() || (in.estimate_valid && (!f_hat.allFinite() || !std::isfinite(in.residual_norm)))) {
    return Status::InvalidInput("measurement or estimate is not finite");
  }
  const Eigen::Vector2d uN = C_ * xc_ + D_ * y;
  xc_next_.noalias() = Ad_ * xc_;
  xc_next_.noalias() += Bd_ * y;
  xc_.swap(xc_next_);

  const double magnitude = !in.estimate_valid ? 0.0
                           : switch_.uses_residual() ? in.residual_norm
                                                     : f_hat.cwiseAbs().maxCoeff();
  const double weight = switch_.update(magnitude, in.estimate_valid);
  const Eigen::Vector2d uC = weight > 0 ? Eigen::Vector2d(-weight * (M_ * f_hat)) : Eigen::Vector2d::Zero();
  const Eigen::Vector2d uN_used = switch_.type() == ControllerType::Passive ? Eigen::Vector2d::Zero() : uN;
  for (int i = 0; i < kInputs; ++i) {
    out.uN[i] = uN_used(i);
    out.uC[i] = uC(i);
    out.u[i] = uN_used(i) + uC(i);
  }
  out.compensation_on = switch_.requested();
  out.compensation_weight = weight;
  out.fault_detected = switch_.detected();
  return Status::Ok();
}

}  // namespace aftc
