// Plant lost, as the observer and controller see it: no sensor sample while a run is in progress
// for 5 loop periods in real time (the plant's own rule for missing commands), or for 10 periods
// and at least 100 ms in lockstep (which has no real-time pace: a step may wait that long for the
// recorder). They act only on samples, so they stop acting at once; this says so (health
// `degraded`, published at the moment the bound passes, and a log line on each change) and
// notices the samples' return at the first one.
#pragma once

#include <spdlog/spdlog.h>

#include <algorithm>
#include <string>

namespace aftc::app {

class PlantSilence {
 public:
  /// rate_hz: the loop's rate. The real-time bound applies until set_realtime(false).
  explicit PlantSilence(double rate_hz)
      : realtime_bound_s_(5.0 / rate_hz), lockstep_bound_s_(std::max(0.1, 10.0 / rate_hz)), bound_s_(realtime_bound_s_) {}

  /// The bound of a run's timing (call when a run is taken up).
  void set_realtime(bool realtime) { bound_s_ = realtime ? realtime_bound_s_ : lockstep_bound_s_; }

  /// When the plant is silent if no sample comes after the one handled at `last_sample_ns`
  /// (CLOCK_MONOTONIC ns): the node's poll is due then. 0 while none was handled, or when the
  /// silence was already declared.
  long long silent_at_ns(long long last_sample_ns) const {
    return last_sample_ns > 0 && !silent_ ? last_sample_ns + static_cast<long long>(bound_s_ * 1e9) + 1 : 0;
  }

  /// A node's poll at now_ns: the bound has just passed (the silence is to be declared now).
  bool declare_due(long long now_ns, long long last_sample_ns) const {
    const long long at = silent_at_ns(last_sample_ns);
    return at > 0 && now_ns >= at;
  }
  /// A node's wake-up: the earlier of `other_ns` (its own next time) and silent_at_ns.
  long long wake_ns(long long other_ns, long long last_sample_ns) const {
    const long long at = silent_at_ns(last_sample_ns);
    return at > 0 && at < other_ns ? at : other_ns;
  }

  /// A sample was handled: a declared silence is over now (logged), not at the next health
  /// update, so the bound is armed again from this sample (a plant lost right after a short
  /// silence is declared 5 periods after its last sample, like any other).
  void sample_handled() { end_silence(); }

  /// `last_sample_ns`: wall time of the last sample handled (0: none yet). Returns true while silent.
  bool update(long long now_ns, long long last_sample_ns, unsigned long long last_seq, const char* what_stops) {
    silent_s_ = last_sample_ns > 0 ? (now_ns - last_sample_ns) * 1e-9 : 0.0;
    const bool silent = last_sample_ns > 0 && silent_s_ > bound_s_;
    if (!silent) {
      end_silence();
      return false;
    }
    if (!silent_) spdlog::warn("no samples from the plant for {:.3f} s (last sample {}): {}", silent_s_, last_seq, what_stops);
    silent_ = true;
    detail_ = fmt::format("no samples from the plant for {:.3f} s (last sample {}): {}", silent_s_, last_seq, what_stops);
    return true;
  }
  bool silent() const { return silent_; }
  const std::string& detail() const { return detail_; }
  double bound_s() const { return bound_s_; }

 private:
  void end_silence() {
    if (silent_) spdlog::info("samples from the plant are back");
    silent_ = false;
  }
  double realtime_bound_s_;
  double lockstep_bound_s_;
  double bound_s_;
  double silent_s_ = 0;
  bool silent_ = false;
  std::string detail_;
};

}  // namespace aftc::app
