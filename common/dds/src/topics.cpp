#include "aftc/dds/topics.hpp"

#include <cmath>
#include <cstdio>

namespace aftc::dds {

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
  if (c.action() > static_cast<unsigned char>(RunAction::Start)) return "unknown action " + std::to_string(c.action());
  if (c.timing() > static_cast<unsigned char>(Timing::Lockstep)) return "unknown timing " + std::to_string(c.timing());
  if (!std::isfinite(c.duration_s()) || c.duration_s() > kMaxRunDurationS) {
    char text[96];
    std::snprintf(text, sizeof text, "duration_s %g is not finite or above 3600 s", c.duration_s());
    return text;
  }
  if (!std::isfinite(c.rate_hz()) || std::abs(c.rate_hz() - loop_rate_hz) > 1e-6 * loop_rate_hz) {
    char text[160];
    std::snprintf(text, sizeof text, "the run needs %g Hz, this component runs at %g Hz (--rate, rate_hz)",
                  c.rate_hz(), loop_rate_hz);
    return text;
  }
  return {};
}

void report_refused_run(aftc_msgs::ComponentHealth& health, unsigned run_id, const std::string& reason) {
  health.refused_run_id(run_id);
  health.refusal_reason(reason.substr(0, 255));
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
  const Status checked = check_fault_event(check);
  if (checked) return "";
  return std::string(checked.reason) + " (value = " + std::to_string(check.value) + ")";
}

aftc_msgs::FaultCommand to_fault_command(const FaultEvent& e, unsigned vehicle_id, unsigned run_id) {
  aftc_msgs::FaultCommand c;
  c.vehicle_id(vehicle_id);
  c.id(e.id.substr(0, 32));
  c.run_id(run_id);
  c.actuator(static_cast<unsigned char>(e.actuator));
  c.kind(static_cast<unsigned char>(e.kind));
  c.value(e.value);
  c.at_time_s(e.time_s);
  return c;
}

}  // namespace aftc::dds
