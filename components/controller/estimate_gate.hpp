// The controller's rule for its fault estimates in realtime (pure, no DDS, no clock): the newest
// estimate is fresh while it is at most `stale_samples` older than the sample being answered.
// A sample without a fresh estimate (after the first `stale_samples` of a run, when the
// observer may not have answered yet) means the observer is lost: compensation is withheld
// (Controller I only) until `settle_samples` consecutive fresh estimates of a returning observer,
// which restarts from zero and must converge first.
#pragma once

namespace aftc::controller {

class EstimateGate {
 public:
  enum class Change { None, Lost, Settled };
  struct Verdict {
    bool fresh = false;  ///< the newest estimate may be used for this sample
    bool valid = false;  ///< compensation may use it (fresh and not waiting to settle)
    Change change = Change::None;
  };

  EstimateGate(int stale_samples, int settle_samples) noexcept
      : stale_(static_cast<unsigned long long>(stale_samples)), settle_(static_cast<unsigned long long>(settle_samples)) {}

  void reset() noexcept {
    lost_ = false;
    fresh_streak_ = 0;
  }

  /// Sample k of the run; `have_estimate`: an estimate arrived this run, the newest for sample
  /// `estimate_seq`.
  Verdict update(unsigned long long k, bool have_estimate, unsigned long long estimate_seq) noexcept {
    Verdict v;
    if (have_estimate && estimate_seq + stale_ >= k) {
      v.fresh = true;
      if (lost_ && ++fresh_streak_ >= settle_) {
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
    }
    return v;
  }

  bool lost() const noexcept { return lost_; }
  unsigned long long fresh_streak() const noexcept { return fresh_streak_; }

 private:
  unsigned long long stale_, settle_;
  bool lost_ = false;
  unsigned long long fresh_streak_ = 0;
};

}  // namespace aftc::controller
