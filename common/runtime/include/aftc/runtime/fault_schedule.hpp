// Actuator faults: a time-ordered schedule of events per actuator, and the state machine that
// turns a commanded force into the applied force.
//
//   applied_i(t) = stuck_i ? stuck_force_i : effectiveness_i * u_cmd_i + offset_i(t)
//
// offset_i(t) is piecewise linear (the paper's exosystem xf' = delta: slope-switching ramps)
// plus steps. Events (amplitudes in newtons):
//   ramp      value = slope [N/s] from t on (slope 0 holds the current offset); the offset is
//             continuous: offset(t) = offset(t_e) + slope (t - t_e)
//   offset    value = step to this offset [N] (slope reset to 0)
//   loss      value = effectiveness in [0, 1] (1 = healthy)
//   stuck     the actuator holds the force it applied at t_e, stuck_force = eff u_cmd(t_e) +
//             offset(t_e) (value ignored): offset and effectiveness are frozen into it, offset()
//             stays at offset(t_e), and ramp/offset/loss/stuck events are ignored until 'clear'
//   clear     back to healthy: offset 0, slope 0, effectiveness 1, not stuck
// Events with the same time are applied in schedule order (constructor: stable sort; add():
// after the pending events with that time). Actuator::Both applies an event to both.
// The true fault in the paper's sense is the equivalent additive force applied_i - u_cmd_i;
// divided by the fault gain (M = 50 N) it is in the paper's fault units.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "aftc/runtime/status.hpp"

namespace aftc {

enum class Actuator { Front = 0, Rear = 1, Both = 2 };
enum class FaultKind { Ramp, Offset, Loss, Stuck, Clear };

const char* to_string(Actuator a);
const char* to_string(FaultKind k);
/// Parse "front" | "rear" | "both" and "ramp" | "offset" | "loss" | "stuck" | "clear"
/// (case-insensitive); nullopt for an unknown name.
[[nodiscard]] std::optional<Actuator> parse_actuator(const std::string& s);
[[nodiscard]] std::optional<FaultKind> parse_fault_kind(const std::string& s);

struct FaultEvent {
  double time_s = 0;
  Actuator actuator = Actuator::Both;
  FaultKind kind = FaultKind::Clear;
  double value = 0;  ///< slope [N/s] | offset [N] | effectiveness [0..1] | unused
  std::string id;    ///< optional identifier (fault commands over DDS carry one)
};

/// Ok if the event is valid, else InvalidInput with a static reason that starts with the field
/// ("time_s: ...", "value: ..."): negative or non-finite time, unknown actuator or kind,
/// non-finite value, effectiveness outside [0, 1]. Used on the plant's real-time path.
Status check_fault_event(const FaultEvent& e) noexcept;

/// State of the two actuators under a fault schedule.
class ActuatorFaults {
 public:
  /// Events are sorted by time (stable); throws std::invalid_argument naming the first invalid event.
  explicit ActuatorFaults(std::vector<FaultEvent> schedule = {});

  /// Adds an event at run time (e.g. a fault command). Returns false (and changes nothing) if
  /// the event is invalid or lies before the last processed time (the largest t given to
  /// advance_to; an event at exactly that time is accepted and applied by the next advance_to);
  /// noexcept: no allocation if capacity allows and the id fits std::string's small buffer
  /// (15 chars), reserve() first on real-time paths; false if an allocation fails.
  bool add(const FaultEvent& e) noexcept;
  void reserve(std::size_t n) { schedule_.reserve(n); }

  /// Processes all events with time <= t, given the commanded forces at that moment (needed
  /// for 'stuck'). Call once per control step with t non-decreasing.
  void advance_to(double t, const std::array<double, 2>& u_cmd) noexcept;

  /// Applied forces at time t (t within the current step, after advance_to(t0)); the offset
  /// is linear in t between events. noexcept, no allocation.
  std::array<double, 2> applied(const std::array<double, 2>& u_cmd, double t) const noexcept;

  /// Additive offset part at time t [N].
  std::array<double, 2> offset(double t) const noexcept;

  /// Time of the next unprocessed event (infinity if none): the plant stops its integrator there.
  double next_event_time() const noexcept;

  double effectiveness(int i) const noexcept { return eff_[i]; }
  bool stuck(int i) const noexcept { return stuck_[i]; }
  /// True if any actuator is currently faulty (|offset| > 1e-9 N, slope != 0, eff < 1 or stuck).
  bool any_active() const noexcept;

 private:
  std::vector<FaultEvent> schedule_;
  std::size_t next_ = 0;
  double last_time_ = 0;
  std::array<double, 2> offset0_{0, 0};  // offset at t_ref_
  std::array<double, 2> slope_{0, 0};
  std::array<double, 2> t_ref_{0, 0};
  std::array<double, 2> eff_{1, 1};
  std::array<bool, 2> stuck_{false, false};
  std::array<double, 2> stuck_force_{0, 0};
};

}  // namespace aftc
