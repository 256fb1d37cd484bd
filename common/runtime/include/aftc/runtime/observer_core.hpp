// Observer core: the augmented H-infinity fault observer (Theorem 1), discretized exactly
// (ZOH at the loop rate). Pure; time injected.
//
//   inputs per sample k: y_k [zs' m/s, phi' rad/s, defl_f m, defl_r m], u_k [N] (total command
//   uN + uC that was applied from t_k)
//   s_hat_{k+1} = Ad s_hat_k + Bd [u_k; y_k]
//   outputs: f_hat_{k+1} = Cef s_hat_{k+1} [fault units; x M = N]: it depends on data up to k only,
//   so the controller can use it at k+1 without waiting (the observer is off the critical path);
//   residual r_k = y_k - Ce s_hat_k (innovation, before the update).
// With an actuator lag in the gains (config.actuator.time_constant_s > 0) the observer is driven
// by the modelled actuator force F_hat (F' = (u - F)/tau, discretized exactly together with the
// observer: sampled_gains.hpp), so that the lag is not read as a fault.
#pragma once

#include <array>

#include "aftc/model/gains.hpp"
#include "aftc/model/halfcar_model.hpp"
#include "aftc/runtime/status.hpp"
#include "aftc/model/sampled_gains.hpp"

namespace aftc {

struct ObserverOutput {
  std::array<double, kFaults> f_hat{};            ///< estimate for the next sample [fault units]
  std::array<double, kStates> x_hat{};            ///< plant state estimate (next sample)
  std::array<double, kMeasurements> residual{};   ///< innovation y_k - Ce s_hat_k
  double residual_norm = 0;                       ///< ||residual||_2 with y scaled by eps_obs
};

class ObserverCore {
 public:
  /// Throws std::invalid_argument for a non-positive rate.
  ObserverCore(const LoopGains& design, double rate_hz);

  void reset() noexcept;
  /// Processes sample k. Returns InvalidInput (state unchanged) if any input is not finite.
  Status step(const std::array<double, kMeasurements>& y, const std::array<double, kInputs>& u,
            ObserverOutput& out) noexcept;
  /// The last step used input u_used, but u_applied was really applied (a late command the plant
  /// replaced by the held one): corrects the state exactly, s_hat += Bd_u (u_applied - u_used).
  void correct_last_input(const std::array<double, kInputs>& u_used,
                          const std::array<double, kInputs>& u_applied) noexcept;
  /// Ce s_hat_k: the measurement the observer expects now (replaces a rejected one).
  std::array<double, kMeasurements> predicted_measurement() const noexcept;
  /// Current estimate f_hat_k (before step k).
  std::array<double, kFaults> f_hat() const noexcept;
  double sample_time_s() const noexcept { return T_; }

 private:
  Eigen::Matrix<double, kAugmentedStates, kAugmentedStates> Ad_;
  Eigen::Matrix<double, kAugmentedStates, kInputs + kMeasurements> Bd_;
  Eigen::Matrix<double, kMeasurements, kAugmentedStates> Ce_;
  Eigen::Matrix<double, kAugmentedStates, 1> s_hat_;
  // Actuator lag (has_actuator_): s_{k+1} += AdsF F_k, F_{k+1} = AdFF F_k + BdFu u_k.
  bool has_actuator_ = false;
  Eigen::Matrix<double, kAugmentedStates, kInputs> AdsF_ = Eigen::Matrix<double, kAugmentedStates, kInputs>::Zero();
  Eigen::Matrix<double, kInputs, kInputs> AdFF_ = Eigen::Matrix<double, kInputs, kInputs>::Zero();
  Eigen::Matrix<double, kInputs, kInputs> BdFu_ = Eigen::Matrix<double, kInputs, kInputs>::Zero();
  Eigen::Matrix<double, kInputs, 1> F_hat_ = Eigen::Matrix<double, kInputs, 1>::Zero();
  double residual_scale_ = 1;
  double T_ = 0;
};

}  // namespace aftc
