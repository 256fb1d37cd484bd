// The loop rate a node reports in its health: events (steps, estimates, commands) counted over
// a window that each reading closes and restarts (pure: times are given, in nanoseconds).
#pragma once

#include <optional>

namespace aftc::app {

class RateMeter {
 public:
  /// Starts a new window at `now_ns` with no events.
  void restart(long long now_ns) noexcept {
    window_start_ns_ = now_ns;
    events_ = 0;
  }
  void count(unsigned long long events = 1) noexcept { events_ += events; }
  unsigned long long events() const noexcept { return events_; }

  /// Closes the window at `now_ns` and starts the next one there. Returns the events per second
  /// over the closed window, or nothing if it saw no events or has no length.
  std::optional<double> close(long long now_ns) noexcept {
    const long long length_ns = now_ns - window_start_ns_;
    const unsigned long long events = events_;
    restart(now_ns);
    if (events == 0 || length_ns <= 0) return std::nullopt;
    return events / (length_ns * 1e-9);
  }

 private:
  long long window_start_ns_ = 0;
  unsigned long long events_ = 0;
};

}  // namespace aftc::app
