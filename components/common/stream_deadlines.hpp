// A node's deadline monitoring of its periodic streams, counted from arrival stamps
// (aftc/runtime/deadline_monitor.hpp): the periodic input it waits for and its own periodic
// output. Armed for a real-time run only; in lockstep (and with no run) the health says the
// counts are not applicable. Not thread-safe: the node guards it with its own mutex.
#pragma once

#include "aftc/dds/topics.hpp"
#include "aftc/runtime/deadline_monitor.hpp"

namespace aftc::app {

struct StreamDeadlines {
  DeadlineMonitor input;   ///< arrivals of the periodic input (all its periodic readers together)
  DeadlineMonitor output;  ///< the node's own periodic writes

  /// A real-time run begins: both streams are monitored from their first stamp.
  void arm(double input_deadline_ms, double output_deadline_ms) noexcept {
    input.arm(static_cast<long long>(input_deadline_ms * 1e6));
    output.arm(static_cast<long long>(output_deadline_ms * 1e6));
    applies_ = true;
  }
  /// The real-time run ended: its counts stay (they are the run's), no open gap counts any more.
  void disarm() noexcept {
    input.disarm();
    output.disarm();
  }
  /// A lockstep run (or none): no deadline, the counts are not applicable.
  void not_applicable() noexcept {
    input = DeadlineMonitor{};
    output = DeadlineMonitor{};
    applies_ = false;
  }
  bool applies() const noexcept { return applies_; }
  /// The health's deadline fields at `now_ns`.
  void report(long long now_ns, aftc_msgs::ComponentHealth& h) const {
    h.deadline_monitored(applies_);
    h.deadline_missed_reader(input.misses(now_ns));
    h.deadline_missed_writer(output.misses(now_ns));
    h.deadline_ms(input.deadline_ns() * 1e-6);
    h.longest_gap_ms(input.longest_gap_ns(now_ns) * 1e-6);
  }

 private:
  bool applies_ = false;
};

}  // namespace aftc::app
