// Fault isolation per actuator: from the observer's estimate and the commanded force, tells
// which kind of fault acts. Pure; time injected; step() is noexcept and does not allocate.
//
// Per actuator i and sample k, all in newtons and all seen through the fault-estimation filter
// T of the observer (DC gain 1; ControllerCore computes them exactly, by the observer's
// linearity: f_hat(y, u) = f_hat(y, 0) + f_hat(0, u)):
//   g = (M f_hat)_i           the equivalent additive fault force as estimated
//   x = T uN_i                Controller I's part of the command (independent of f_hat)
//   a = T u_i + g             the applied force (u_i the total command)
// The raw command cannot be used: f_hat follows a fault only within the estimation bandwidth
// (a few rad/s), so u + M f_hat carries the command's fast part whatever the fault. The command
// as seen, c = a - g = T u, is what the actuator was told; a loss applies a = eff c, exactly and at
// every frequency, whatever law formed u. c itself cannot be the regressor: the compensation
// -M f_hat makes it correlated with any fault. x (Controller I's part, which no fault drives) is
// the instrument: e_a = <x~, a~> / <x~, c~> estimates eff without bias under Controller I, II, the
// reconfigured laws and their switching, and an additive fault (uncorrelated with x) gives 1.
// Over a sliding window of N = window_s * rate samples, x, a and g are detrended (least squares
// fit of c0 + c1 tau removed), so that a ramping offset like the paper's fault is absorbed.
// On the detrended parts:
//   sigma_x = rms(x~) (excitation), sigma_a = rms(a~), e_a = <x~, a~> / <x~, c~>,
//   c0 = mean(a) - e_a mean(c) (the applied force not explained by the command),
//   r2 = <x~, g~>^2 / (<x~, x~> <g~, g~>) (the command explains the estimate), eff = e_a in [0, 1].
// Candidate per sample:
//   |mean g| and rms(g) below active_threshold_n             -> none (unless stuck now: a
//                                                                command that holds the stuck
//                                                                force shows no fault)
//   sigma_x < min_excitation_n                                -> hold the current kind
//   e_a < stuck_max_eff, sigma_a < stuck_ratio sigma_x and |c0| > active_threshold_n
//                                                             -> stuck, force = mean(a)
//   stuck now and e_a <= recover_min_eff                      -> stuck (hold)
//   stuck now, |mean g| and rms(g) below active_threshold_n   -> none
//   eff < loss_max_eff, r2 > loss_min_r2 and |c0| < active_threshold_n
//                                                             -> loss, factor = eff in [0, 1]
//   otherwise                                                 -> additive
// A candidate becomes the isolated kind after confirm_s of consecutive samples with that
// candidate (to none from additive/loss: after release_s). Isolation delay: the window must
// hold mostly faulty samples and the estimate must have converged: measured 0.3-0.8 s on the
// shipped scenarios (docs/fault_tolerance_table.md).
// A stuck actuator at a force below active_threshold_n looks like a total loss (eff ~ 0) until
// noise lifts |c0| above the threshold (stuck-front: 12.2 N, isolated as stuck after 1.6 s).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "aftc/config/config_error.hpp"

namespace aftc {

enum class IsolatedKind { None = 0, Additive = 1, Loss = 2, Stuck = 3 };
const char* to_string(IsolatedKind k);

/// How a loss of effectiveness is answered: additive compensation uC = -M f_hat (as for an
/// offset) or the command rescaled by 1 / eff_hat (eff_hat >= min_effectiveness).
enum class LossResponse { Compensate, Rescale };
const char* to_string(LossResponse r);

/// What drives the healthy actuator while the other is stuck: Controller I's part for it (as
/// without the fault), or the single-actuator controller of the design (single_actuator.hpp),
/// which takes over with the stuck force as a known input; auto: the takeover where it was
/// measured better, that is for a comfort design (Controller I iso_h2 or iso_hinf) whose
/// single-actuator controllers were designed for the comfort objective (takes_over()).
enum class StuckResponse { Auto, ControllerI, Takeover };
const char* to_string(StuckResponse r);

struct IsolationConfig {
  bool enabled = true;              ///< false: every fault is treated as additive (Controller II)
  double window_s = 0.5;            ///< sliding window [s]
  double confirm_s = 0.15;          ///< a candidate must persist this long [s]
  double release_s = 0.5;           ///< back to none after this long without a fault [s]
  double active_threshold_n = 12.5; ///< [N] (0.25 fault units of 50 N, the diagnosis threshold)
  double min_excitation_n = 3.0;    ///< [N] sigma_x needed to judge
  double stuck_ratio = 0.5;         ///< sigma_a / sigma_x below this (and the rest): stuck
  double stuck_max_eff = 0.1;       ///< e_a below this (and the rest): stuck
  double loss_max_eff = 0.9;        ///< eff below this: loss
  double loss_min_r2 = 0.1;         ///< loss only if the command explains the estimate (r2)
  double recover_min_eff = 0.2;     ///< stuck -> following again when e_a above this
  LossResponse loss_response = LossResponse::Compensate;
  StuckResponse stuck_response = StuckResponse::Auto;
  double min_effectiveness = 0.2;   ///< rescaling never divides by less
  double return_fade_s = 0.2;       ///< fade back to the nominal controller after a recovery [s]
  /// While stuck, the command holds the stuck force plus Controller I's part less its low-pass
  /// of this time constant [s]: the release steps by that fast part only.
  double stuck_hold_s = 0.05;
  /// ... and a probe of this amplitude [N] at stuck_probe_hz, so that a release shows even on a
  /// smooth road (it is also in the isolator's instrument; 0: none).
  double stuck_probe_n = 25.0;
  double stuck_probe_hz = 1.0;
  /// No compensation for this long [s] on a freed actuator after its release, and on the other
  /// actuator after one is isolated stuck (their estimates still hold the stuck gap's transient).
  double settle_s = 0.5;
};
/// @throws InvalidSetting naming the field and the rule broken.
void validate_isolation_config(const IsolationConfig& c);

struct IsolationState {
  IsolatedKind kind = IsolatedKind::None;
  double effectiveness = 1.0;  ///< estimated factor (loss), else 1
  double stuck_force_n = 0.0;  ///< estimated stuck force (stuck), else 0
  double since_s = -1.0;       ///< time the current kind was isolated (< 0: never)
};

/// The force a stuck actuator holds as isolated [N]; 0 unless its kind is stuck.
inline double isolated_stuck_force(const IsolationState& s) noexcept {
  return s.kind == IsolatedKind::Stuck ? s.stuck_force_n : 0.0;
}

class FaultIsolator {
 public:
  /// @throws InvalidSetting for a bad config, std::invalid_argument for a bad rate.
  FaultIsolator(const IsolationConfig& config, double rate_hz);
  void reset() noexcept;
  /// One sample per actuator (see the file comment): x = T uN, a = T u + M f_hat, g = M f_hat [N].
  struct Sample {
    std::array<double, 2> x{}, a{}, g{};
  };
  void step(const Sample& in, double t_s) noexcept;
  const IsolationState& state(int actuator) const noexcept { return state_[actuator]; }
  const IsolationConfig& config() const noexcept { return config_; }
  int window_samples() const noexcept { return n_; }

 private:
  IsolatedKind candidate(int i, double& value) const noexcept;
  /// The window's sums of actuator i, from its ring in chronological order.
  void resum(int i) noexcept;
  /// Running sums over the window (updated per sample, summed afresh once per window so that
  /// rounding cannot build up): x, a, g, xx, aa, gg, xa, xg and sum_j j v for v = x, a, g, with j
  /// the chronological index 0..n-1.
  enum Sum { kX, kA, kG, kXX, kAA, kGG, kXA, kXG, kJX, kJA, kJG, kSums };
  std::array<std::array<double, kSums>, 2> sums_{};
  IsolationConfig config_;
  int n_ = 1;
  int confirm_ = 1;
  int release_ = 1;
  long count_ = 0;   // samples seen (the window is full once count_ >= n_)
  int head_ = 0;     // ring position of the next sample
  std::array<std::vector<double>, 2> x_, a_, g_;
  std::array<IsolationState, 2> state_{};
  std::array<IsolatedKind, 2> pending_{};
  std::array<int, 2> pending_count_{};
  std::array<double, 2> pending_value_{};
};

}  // namespace aftc
