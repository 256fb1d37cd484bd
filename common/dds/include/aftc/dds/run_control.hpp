// Run control as it travels (RunControl's action and timing values) and the check of a run
// control against the component that received it. No generated types and no DDS: the pure node
// lifecycle (components/common/run_lifecycle.hpp) uses it too.
#pragma once

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

namespace aftc::dds {

enum class RunAction : unsigned char { Stop = 0, Prepare = 1, Start = 2 };
enum class Timing : unsigned char { Realtime = 0, Lockstep = 1 };

/// Why a request received over the wire is refused (the text goes into the refusal message:
/// an acknowledgement or the component's health); nullopt when it is accepted.
using Refusal = std::optional<std::string>;

/// Longest run a RunControl may ask for [s] (the scenario files' limit); <= 0 means until stopped.
constexpr double kMaxRunDurationS = 3600.0;

/// The timing of a RunControl's `timing` value (1 lockstep, anything else realtime).
inline Timing timing_of(unsigned char wire) { return wire == 1 ? Timing::Lockstep : Timing::Realtime; }

/// Checks a Prepare/Start run control (its wire values) against the component that received it:
/// action and timing known, duration finite and at most kMaxRunDurationS, rate_hz equal to
/// `loop_rate_hz` (the component's gains and schedule are for that rate). nullopt if
/// acceptable, else the refusal's text.
[[nodiscard]] inline Refusal run_control_refusal(unsigned char action, unsigned char timing, double duration_s,
                                                 double rate_hz, double loop_rate_hz) {
  if (action > static_cast<unsigned char>(RunAction::Start)) return "unknown action " + std::to_string(action);
  if (timing > static_cast<unsigned char>(Timing::Lockstep)) return "unknown timing " + std::to_string(timing);
  if (!std::isfinite(duration_s) || duration_s > kMaxRunDurationS) {
    char text[96];
    std::snprintf(text, sizeof text, "duration_s %g is not finite or above 3600 s", duration_s);
    return text;
  }
  if (!std::isfinite(rate_hz) || std::abs(rate_hz - loop_rate_hz) > 1e-6 * loop_rate_hz) {
    char text[160];
    std::snprintf(text, sizeof text, "the run needs %g Hz, this component runs at %g Hz (--rate, rate_hz)", rate_hz,
                  loop_rate_hz);
    return text;
  }
  return std::nullopt;
}

}  // namespace aftc::dds
