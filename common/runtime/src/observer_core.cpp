#include "aftc/runtime/observer_core.hpp"

#include <cmath>
#include <stdexcept>


namespace aftc {

ObserverCore::ObserverCore(const LoopGains& design, double rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("observer: rate must be > 0 Hz");
  T_ = 1.0 / rate_hz;
  const DiscreteStateSpace d = sampled_observer(design, rate_hz);
  constexpr int n = kAugmentedStates;
  has_actuator_ = d.Ad.rows() == n + kInputs;
  Ad_ = d.Ad.topLeftCorner(n, n);
  Bd_ = d.Bd.topRows(n);
  Ce_ = d.C.leftCols(n);
  if (has_actuator_) {
    AdsF_ = d.Ad.topRightCorner(n, kInputs);
    AdFF_ = d.Ad.bottomRightCorner(kInputs, kInputs);
    BdFu_ = d.Bd.bottomLeftCorner(kInputs, kInputs);
  }
  residual_scale_ = 1.0 / design.config.design.observer.eps_obs;
  reset();
}

void ObserverCore::reset() noexcept {
  s_hat_.setZero();
  F_hat_.setZero();
}

std::array<double, kFaults> ObserverCore::f_hat() const noexcept {
  return {s_hat_(kStates), s_hat_(kStates + 1)};
}

std::array<double, kMeasurements> ObserverCore::predicted_measurement() const noexcept {
  const Eigen::Matrix<double, kMeasurements, 1> y = Ce_ * s_hat_;
  return {y(0), y(1), y(2), y(3)};
}

void ObserverCore::correct_last_input(const std::array<double, kInputs>& u_used,
                                      const std::array<double, kInputs>& u_applied) noexcept {
  Eigen::Matrix<double, kInputs, 1> du;
  for (int i = 0; i < kInputs; ++i) du(i) = u_applied[i] - u_used[i];
  if (!du.allFinite()) return;
  s_hat_.noalias() += Bd_.leftCols<kInputs>() * du;
  if (has_actuator_) F_hat_.noalias() += BdFu_ * du;
}

Status ObserverCore::step(const std::array<double, kMeasurements>& y, const std::array<double, kInputs>& u,
                          ObserverOutput& out) noexcept {
  Eigen::Matrix<double, kInputs + kMeasurements, 1> in;
  for (int i = 0; i < kInputs; ++i) in(i) = u[i];
  for (int i = 0; i < kMeasurements; ++i) in(kInputs + i) = y[i];
  if (!in.allFinite()) return Status::InvalidInput("measurement or command is not finite");
  const Eigen::Matrix<double, kMeasurements, 1> r = in.tail<kMeasurements>() - Ce_ * s_hat_;
  if (has_actuator_) {
    const Eigen::Matrix<double, kAugmentedStates, 1> drive = AdsF_ * F_hat_;
    s_hat_ = Ad_ * s_hat_ + Bd_ * in + drive;
    F_hat_ = AdFF_ * F_hat_ + BdFu_ * in.head<kInputs>();
  } else {
    s_hat_ = Ad_ * s_hat_ + Bd_ * in;
  }
  for (int i = 0; i < kMeasurements; ++i) out.residual[i] = r(i);
  out.residual_norm = r.norm() * residual_scale_;
  for (int i = 0; i < kStates; ++i) out.x_hat[i] = s_hat_(i);
  out.f_hat = f_hat();
  return Status::Ok();
}

}  // namespace aftc
