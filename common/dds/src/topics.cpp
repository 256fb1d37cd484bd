#include "aftc/dds/topics.hpp"

#include <cmath>
#include <cstdio>
#include <type_traits>
#include <utility>

namespace aftc::dds {

namespace {
// The text limits (topics.hpp) come from the IDL constants; these keep the constants equal to
// the bounds of the generated fields.
template <class Field>
constexpr std::size_t bound_of() {
  return std::decay_t<Field>::max_size;
}
using Health = aftc_msgs::ComponentHealth;
static_assert(bound_of<decltype(std::declval<Health&>().detail())>() == aftc_msgs::DETAIL_MAX_LEN);
static_assert(bound_of<decltype(std::declval<Health&>().last_fault_command_reason())>() == aftc_msgs::FAULT_REASON_MAX_LEN);
static_assert(bound_of<decltype(std::declval<Health&>().refusal_reason())>() == aftc_msgs::REFUSAL_REASON_MAX_LEN);
static_assert(bound_of<decltype(std::declval<Health&>().security_subject())>() == aftc_msgs::SECURITY_SUBJECT_MAX_LEN);
static_assert(bound_of<decltype(std::declval<Health&>().last_fault_command_id())>() == aftc_msgs::ID_MAX_LEN);
static_assert(bound_of<decltype(std::declval<aftc_msgs::FaultCommand&>().id())>() == aftc_msgs::ID_MAX_LEN);
}  // namespace

const char* to_string(HealthState s) {
  switch (s) {
    case HealthState::Starting: return "starting";
    case HealthState::Ready: return "ready";
    case HealthState::Running: return "running";
    case HealthState::Degraded: return "degraded";
    case HealthState::Stopping: return "stopping";
  }
  return "?";
}

bool from_wire(unsigned char v, ControllerType& out) {
  if (v > 2) return false;
  out = static_cast<ControllerType>(v);
  return true;
}
bool from_wire(unsigned char v, CompensationMode& out) {
  if (v > 2) return false;
  out = static_cast<CompensationMode>(v);
  return true;
}

std::string run_control_problem(const aftc_msgs::RunControl& c, double loop_rate_hz) {
  return run_control_problem(c.action(), c.timing(), c.duration_s(), c.rate_hz(), loop_rate_hz);
}

void report_refused_run(aftc_msgs::ComponentHealth& health, unsigned run_id, const std::string& reason) {
  health.refused_run_id(run_id);
  health.refusal_reason(clip(reason, text::kRefusalReason));
}

void clear_refusal(aftc_msgs::ComponentHealth& health) {
  health.refused_run_id(0);
  health.refusal_reason("");
}

std::string to_fault_event(const aftc_msgs::FaultCommand& c, FaultEvent& out) {
  if (c.actuator() > 2) return "unknown actuator " + std::to_string(c.actuator()) + " (0 front, 1 rear, 2 both)";
  if (c.kind() > 4) return "unknown fault kind " + std::to_string(c.kind());
  if (!std::isfinite(c.at_time_s())) return "event time is not finite";
  out.time_s = c.at_time_s();
  out.actuator = static_cast<Actuator>(c.actuator());
  out.kind = static_cast<FaultKind>(c.kind());
  out.value = c.value();
  out.id = c.id();
  FaultEvent check = out;
  if (check.time_s < 0) check.time_s = 0;  // "now" is valid
  return validate_fault_event(check);
}

aftc_msgs::FaultCommand to_fault_command(const FaultEvent& e, unsigned vehicle_id, unsigned run_id) {
  aftc_msgs::FaultCommand c;
  c.vehicle_id(vehicle_id);
  c.id(clip(e.id, text::kId));
  c.run_id(run_id);
  c.actuator(static_cast<unsigned char>(e.actuator));
  c.kind(static_cast<unsigned char>(e.kind));
  c.value(e.value);
  c.at_time_s(e.time_s);
  return c;
}

}  // namespace aftc::dds
