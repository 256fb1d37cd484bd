// The controller's rule for its fault estimates in realtime (pure, no DDS, no clock): the newest
// estimate is fresh while it is at most `stale_samples` older than the sample being answered.
// A sample without a fresh estimate (after the first `stale_samples` of a run, when the
// observer may not have answered yet) means the observer is lost: compensation is withheld
// (Controller I only) until the estimates can be trusted again:
//   - at once when they come back unbroken: one writer estimated every sample from before the
//     loss to now (an observer that was late, or bridged a few lost samples, has kept its state);
//   - else after `settle_samples` consecutive fresh estimates: a restarted observer, or one that
//     lost too many samples and restarted from zero, must converge first.
#pragma once

#include <optional>

namespace aftc::controller {

class EstimateGate {
 public:
  enum class Change { None, Lost, Settled, Resumed };
  struct Verdict {
    bool fresh = false;  ///< the newest estimate may be used for this sample
    bool valid = false;  ///< compensation may use it (fresh and trusted)
    Change change = Change::None;
  };

  EstimateGate(int stale_samples, int settle_samples) noexcept
      : stale_(static_cast<unsigned long long>(stale_samples)), settle_(static_cast<unsigned long long>(settle_samples)) {}

  void reset() noexcept {
    lost_ = false;
    fresh_streak_ = 0;
    seq_at_loss_.reset();
  }

  /// Sample k of the run; `have_estimate`: an estimate arrived this run, the newest for sample
  /// `estimate_seq`; `unbroken_since`: the first sample of the stretch of consecutive estimates
  /// (one writer, no sample missing) that ends with the newest.
  Verdict update(unsigned long long k, bool have_estimate, unsigned long long estimate_seq,
                 unsigned long long unbroken_since) noexcept {
    Verdict v;
    if (have_estimate && estimate_seq + stale_ >= k) {
      v.fresh = true;
      if (lost_ && seq_at_loss_ && unbroken_since <= *seq_at_loss_) {
        lost_ = false;  // the same estimates, late: nothing to converge
        v.change = Change::Resumed;
      } else if (lost_ && ++fresh_streak_ >= settle_) {
        lost_ = false;
        v.change = Change::Settled;
      }
      v.valid = !lost_;
      return v;
    }
    fresh_streak_ = 0;
    if (!lost_ && k > stale_) {
      lost_ = true;
      v.change = Change::Lost;
      seq_at_loss_.reset();
      if (have_estimate) seq_at_loss_ = estimate_seq;
    }
    return v;
  }

  bool lost() const noexcept { return lost_; }
  unsigned long long fresh_streak() const noexcept { return fresh_streak_; }

 private:
  unsigned long long stale_, settle_;
  bool lost_ = false;
  unsigned long long fresh_streak_ = 0;
  std::optional<unsigned long long> seq_at_loss_;  ///< the newest estimate when the loss was declared
};

}  // namespace aftc::controller
