// The plant's real-time schedule (pure, time injected; no DDS, no clock reads).
//
// Sample k is due at t0 + k T (monotonic ns, T = 1/rate). The controller's budget for command k
// runs from when sample k was actually published, not from its due time: a plant that fell
// behind its schedule (preempted, stalled) must not count the controller's commands late and
// end up in the safe state. A plant more than `max_lag_periods` behind re-anchors: the wall-clock
// schedule drops the missed ticks (the simulated time stays continuous, sample k is still
// t = k T) and the overrun is counted. Shorter lags are caught up by publishing at once.
#pragma once

#include <algorithm>
#include <cmath>

namespace aftc::plant {

class RealtimeSchedule {
 public:
  /// period_s > 0, 0 < budget_fraction < 1, max_lag_periods >= 1 (checked by the callers' options).
  RealtimeSchedule(double period_s, double budget_fraction, int max_lag_periods) noexcept
      : period_ns_(period_s * 1e9),
        budget_ns_(static_cast<long long>(std::llround(budget_fraction * period_s * 1e9))),
        max_lag_ns_(static_cast<long long>(std::llround(max_lag_periods * period_s * 1e9))) {}

  /// Sample `first_k` is due at `now_ns`.
  void start(unsigned long long first_k, long long now_ns) noexcept {
    t0_ns_ = now_ns - offset_ns(first_k);
    overruns_ = 0;
    late_publications_ = 0;
    last_overrun_ns_ = 0;
  }

  long long due_ns(unsigned long long k) const noexcept { return t0_ns_ + offset_ns(k); }

  /// Until when the plant waits for command k, sample k having been published at `published_ns`.
  long long command_deadline_ns(unsigned long long k, long long published_ns) const noexcept {
    return std::max(due_ns(k), published_ns) + budget_ns_;
  }

  /// When to publish sample k (after step k - 1 was done at `now_ns`): its due time, or now if
  /// the plant is behind; more than the maximal lag behind, the schedule is re-anchored so that
  /// sample k is due now, and the overrun counted.
  long long publish_at_ns(unsigned long long k, long long now_ns) noexcept {
    const long long due = due_ns(k);
    if (now_ns - due > budget_ns_) ++late_publications_;  // a real-time miss of the plant itself
    if (now_ns - due > max_lag_ns_) {
      t0_ns_ += now_ns - due;
      ++overruns_;
      last_overrun_ns_ = now_ns;
      return now_ns;
    }
    return std::max(due, now_ns);
  }

  unsigned long long overruns() const noexcept { return overruns_; }
  /// Samples published more than the budget after their due time (caught up or re-anchored):
  /// the plant's own real-time misses, which do not count against the controller.
  unsigned long long late_publications() const noexcept { return late_publications_; }
  long long last_overrun_ns() const noexcept { return last_overrun_ns_; }

 private:
  long long offset_ns(unsigned long long k) const noexcept {
    return static_cast<long long>(std::llround(static_cast<double>(k) * period_ns_));
  }

  double period_ns_;
  long long budget_ns_;
  long long max_lag_ns_;
  long long t0_ns_ = 0;
  unsigned long long overruns_ = 0;
  unsigned long long late_publications_ = 0;
  long long last_overrun_ns_ = 0;
};

}  // namespace aftc::plant
