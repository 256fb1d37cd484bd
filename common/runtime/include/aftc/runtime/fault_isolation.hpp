// Fault isolation per actuator: from the observer's estimate and the commanded force, tells
// which kind of fault acts. Pure; time injected; step() is noexcept and does not allocate.
//
// Per actuator i and sample k, all in newtons and all seen through the fault-estimation filter
// T of the observer (a 2 x 2 transfer matrix, DC gain I; ControllerCore computes each part
// exactly, by the observer's linearity: f_hat(y, u) = f_hat(y, 0) + f_hat(0, u)):
//   g  = (M f_hat)_i          the equivalent additive fault force as estimated
//   c  = T_ii u_i             the actuator's own command as its estimate sees it
//   co = T_ij u_j             the other actuator's command as actuator i's estimate sees it
//   x  = (T uN)_i             Controller I's part of the command (independent of f_hat)
//   a  = c + co + g           the applied forces as actuator i's estimate sees them
// The raw command cannot be used: f_hat follows a fault only within the estimation bandwidth
// (a few rad/s), so u + M f_hat carries the command's fast part whatever the fault. Losses eff_i
// and eff_j apply a = eff_i c + eff_j co, exactly and at every frequency, whatever law formed u.
// T is not diagonal: judged on a against c + co, a loss of one actuator reads between its factor
// and the other's 1 (the paper's design, rear at 30 %: 0.35), while a loss of both reads right.
// The other's share is therefore taken out with its factor e_o:
//   e_a = <x~, a~ - e_o co~> / <x~, c~>
// with x as the instrument (c itself cannot be the regressor: the compensation -M f_hat makes it
// correlated with any fault; x, which no fault drives, is not): unbiased under Controller I, II,
// the reconfigured laws and their switching; an additive fault (uncorrelated with x) gives 1, a
// stuck actuator 0. e_o is the other actuator's own e_a in its window (taken with this one's
// factor as isolated) where it shows a fault and its instrument holds, else its factor as
// isolated (0 stuck, eff_hat for a loss, 1 otherwise): a fault that strikes both at once is not
// isolated on either yet, and must not be judged against a healthy other.
// Over a sliding window of N = window_s * rate samples, every signal is detrended (least squares
// fit of c0 + c1 tau removed), so that a ramping offset like the paper's fault is absorbed.
// On the detrended parts, with a_own = a - e_o co (actuator i's own applied force):
//   sigma_x = rms(x~) (excitation), sigma_a = rms(a_own~), r_x = corr(x~, c~) (the instrument's
//   hold: Controller II's compensation can drown Controller I's part, and e_a then means
//   nothing; with r_x < min_instrument_correlation e_a is taken as 0, the stuck hypothesis),
//   explained(f): |mean(a_own) - f mean(c)| < max(active_threshold_n, rms(g) / 2) (the applied
//   force is the command's fraction f: an offset that steps within the window correlates with x
//   by chance, but its intercept carries the offset, most of the fault's rms),
//   r2 = <x~, g~>^2 / (<x~, x~> <g~, g~>) (the command explains the estimate), eff = e_a in [0, 1].
// Candidate per sample:
//   |mean g| and rms(g) below active_threshold_n             -> none (unless stuck now: a
//                                                                command that holds the stuck
//                                                                force shows no fault)
//   sigma_x < min_excitation_n                                -> hold the current kind
//   loss now, r_x weak                                        -> loss held if explained(eff_hat),
//                                                                else additive
//   |e_a| < stuck_max_eff, sigma_a < stuck_ratio sigma_x and either |mean(a_own) - e_a mean(c)|
//   > active_threshold_n or sigma_a < stuck_flat_ratio sigma_x (the force does not move at all:
//   a total loss is stuck at 0 N)                             -> stuck, force = mean(a_own)
//   stuck now and e_a <= recover_min_eff (e_a from the window, whatever r_x: a freed actuator
//   follows its command)                                      -> stuck (hold)
//   stuck now, |mean g| and rms(g) below active_threshold_n   -> none
//   r_x weak                                                  -> additive
//   eff < loss_max_eff, r2 > loss_min_r2 and explained(e_a)   -> loss, factor = eff in [0, 1]
//   otherwise                                                 -> additive
// A candidate becomes the isolated kind after confirm_s of consecutive samples with that
// candidate (to none from additive/loss: after release_s; from stuck to any other kind: after
// recover_confirm_s, since a freed actuator holds the stuck force until then). Isolation delay:
// the window must hold mostly faulty samples and the estimate must have converged: measured
// 0.3-0.8 s on the shipped scenarios (docs/fault_tolerance_table.md).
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
  /// ... except the return of a stuck actuator to its command, confirmed after this long [s]:
  /// until then the freed actuator keeps the stuck force where the nominal law would already act
  double recover_confirm_s = 0.05;
  double release_s = 0.5;           ///< back to none after this long without a fault [s]
  double active_threshold_n = 12.5; ///< [N] (0.25 fault units of 50 N, the diagnosis threshold)
  double min_excitation_n = 3.0;    ///< [N] sigma_x needed to judge
  /// corr(x~, c~) needed for a factor (below: a loss is held, stuck judged on the force alone)
  double min_instrument_correlation = 0.3;
  double stuck_ratio = 0.5;         ///< sigma_a / sigma_x below this (and the rest): stuck
  /// sigma_a / sigma_x below this: stuck whatever the force's level (a total loss is stuck at 0 N)
  double stuck_flat_ratio = 0.05;
  double stuck_max_eff = 0.1;       ///< |e_a| below this (and the rest): stuck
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
  /// One sample per actuator i (see the file comment) [N]: x = T_ii uN_i, c = T_ii u_i,
  /// c_cross = T_ij u_j, g = (M f_hat)_i.
  struct Sample {
    std::array<double, 2> x{}, c{}, c_cross{}, g{};
  };
  void step(const Sample& in, double t_s) noexcept;
  const IsolationState& state(int actuator) const noexcept { return state_[actuator]; }
  const IsolationConfig& config() const noexcept { return config_; }
  int window_samples() const noexcept { return n_; }

 private:
  /// The window's sums of actuator i, from its ring in chronological order.
  void resum(int i) noexcept;
  // The signals of a window (a = c + co + g) and the products summed over it.
  enum Signal { kX, kC, kCo, kA, kG, kSignals };
  enum Product { kXX, kAA, kGG, kXA, kXC, kXCo, kXG, kACo, kCoCo, kCC, kProducts };
  static constexpr std::array<std::array<int, 2>, kProducts> kProductOf{
      {{kX, kX}, {kA, kA}, {kG, kG}, {kX, kA}, {kX, kC}, {kX, kCo}, {kX, kG}, {kA, kCo}, {kCo, kCo}, {kC, kC}}};
  /// Running sums over the window (updated per sample, summed afresh once per window so that
  /// rounding cannot build up): per signal v sum v and sum_j j v (j the chronological index
  /// 0..n-1), and the products above.
  struct Sums {
    std::array<double, kSignals> sum{}, sum_j{};
    std::array<double, kProducts> product{};
  };
  /// A window's detrended moments <p~, q~> and what the rules ask of them.
  struct Window {
    double mean_g = 0, rms_g = 0;
    double cxx = 0, caa = 0, cgg = 0, cxa = 0, cxc = 0, cxco = 0, cxg = 0, caco = 0, ccoco = 0, ccc = 0;
    bool quiet = true;    // |mean g| and rms(g) below active_threshold_n
    bool judged = false;  // sigma_x >= min_excitation_n
    double instrument_r = 0;  // corr(x~, c~)
  };
  Window window(int i) const noexcept;
  /// e_a = <x~, a~ - other co~> / <x~, c~>: the own factor, the other's applied share taken out.
  double own_factor(const Window& w, double other) const noexcept;
  /// The factor actuator i applies as isolated: 0 stuck, eff_hat for a loss, else 1.
  double isolated_factor(int i) const noexcept;
  IsolatedKind candidate(int i, const Window& w, double other, double& value) const noexcept;
  std::array<Sums, 2> sums_{};
  IsolationConfig config_;
  int n_ = 1;
  int confirm_ = 1;
  int recover_confirm_ = 1;
  int release_ = 1;
  long count_ = 0;   // samples seen (the window is full once count_ >= n_)
  int head_ = 0;     // ring position of the next sample
  std::array<std::array<std::vector<double>, kSignals>, 2> ring_;  // per actuator and signal
  std::array<IsolationState, 2> state_{};
  std::array<IsolatedKind, 2> pending_{};
  std::array<int, 2> pending_count_{};
  std::array<double, 2> pending_value_{};
};

}  // namespace aftc
