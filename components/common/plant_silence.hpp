// Plant lost, as the observer and controller see it: no sensor sample for 10 loop periods and at
// least 100 ms while a run is in progress. They act only on samples, so they stop acting at once;
// this says so (health `degraded`, a log line on each change) and notices the samples' return.
#pragma once

#include <spdlog/spdlog.h>

#include <algorithm>
#include <string>

namespace aftc::app {

class PlantSilence {
 public:
  explicit PlantSilence(double rate_hz) : bound_s_(std::max(0.1, 10.0 / rate_hz)) {}

  /// `last_sample_ns`: wall time of the last sample handled (0: none yet). Returns true while silent.
  bool update(long long now_ns, long long last_sample_ns, unsigned long long last_seq, const char* what_stops) {
    silent_s_ = last_sample_ns > 0 ? (now_ns - last_sample_ns) * 1e-9 : 0.0;
    const bool silent = last_sample_ns > 0 && silent_s_ > bound_s_;
    if (silent && !silent_) {
      spdlog::warn("no samples from the plant for {:.3f} s (last sample {}): {}", silent_s_, last_seq, what_stops);
    } else if (!silent && silent_) {
      spdlog::info("samples from the plant are back");
    }
    silent_ = silent;
    if (silent) {
      detail_ = fmt::format("no samples from the plant for {:.3f} s (last sample {}): {}", silent_s_, last_seq, what_stops);
    }
    return silent;
  }
  const std::string& detail() const { return detail_; }
  double bound_s() const { return bound_s_; }

 private:
  double bound_s_;
  double silent_s_ = 0;
  bool silent_ = false;
  std::string detail_;
};

}  // namespace aftc::app
