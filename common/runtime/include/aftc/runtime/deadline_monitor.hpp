// Deadline monitoring from arrival stamps (pure, time injected; no DDS, no clock reads).
//
// A miss is one gap between two consecutive arrivals (or writes) of a periodic stream that is
// longer than the deadline; a gap still open (nothing since the last arrival for longer than the
// deadline) counts as one miss too, once, and stays that one miss when it closes. Every counted
// miss is therefore a measured gap: the figure can be checked against recorded stamps. Fast DDS
// 2.9.1's own deadline counter is not used for the figures: it rounds its timer down to whole
// milliseconds, fires about 1 ms early and counts while data flows on a loaded machine.
//
// Monitoring applies while armed only: in a real-time run, from its first arrival to its end.
// A lockstep step has no deadline: there the monitor stays disarmed and its counts are not
// applicable.
#pragma once

#include <algorithm>

namespace aftc {

class DeadlineMonitor {
 public:
  /// Starts monitoring a stream with this deadline (> 0): counts restart, the first arrival
  /// opens the first gap.
  void arm(long long deadline_ns) noexcept {
    deadline_ns_ = deadline_ns;
    armed_ = deadline_ns > 0;
    last_ns_ = 0;
    closed_misses_ = 0;
    longest_gap_ns_ = 0;
  }
  /// Stops monitoring (the run ended or is lockstep): the closed gaps stay counted; the gap
  /// after the last arrival is not a miss (the stream ended with the run).
  void disarm() noexcept { armed_ = false; }
  void arrived(long long now_ns) noexcept {
    if (!armed_) return;
    if (last_ns_ > 0) close_gap(now_ns);
    last_ns_ = now_ns;
  }

  bool armed() const noexcept { return armed_; }
  long long deadline_ns() const noexcept { return deadline_ns_; }
  /// Gaps longer than the deadline so far, the open one included.
  unsigned long long misses(long long now_ns) const noexcept {
    return closed_misses_ + (open_miss(now_ns) ? 1 : 0);
  }
  /// The longest gap so far, the open one included [ns].
  long long longest_gap_ns(long long now_ns) const noexcept {
    return std::max(longest_gap_ns_, armed_ && last_ns_ > 0 ? now_ns - last_ns_ : 0);
  }

 private:
  bool open_miss(long long now_ns) const noexcept { return armed_ && last_ns_ > 0 && now_ns - last_ns_ > deadline_ns_; }
  void close_gap(long long now_ns) noexcept {
    const long long gap = now_ns - last_ns_;
    longest_gap_ns_ = std::max(longest_gap_ns_, gap);
    if (gap > deadline_ns_) ++closed_misses_;
  }

  long long deadline_ns_ = 0;
  bool armed_ = false;
  long long last_ns_ = 0;
  unsigned long long closed_misses_ = 0;
  long long longest_gap_ns_ = 0;
};

}  // namespace aftc
