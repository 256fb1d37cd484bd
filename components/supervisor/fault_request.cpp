#include "fault_request.hpp"

#include <algorithm>
#include <cstdio>

#include "aftc/dds/topics.hpp"

namespace aftc::supervisor {

std::optional<FaultEvent> make_fault_event(const FaultRequest& r, double fault_gain_n, std::string& error) {
  FaultEvent e;
  const std::optional<Actuator> actuator = parse_actuator(r.actuator);
  if (!actuator) {
    error = "actuator '" + r.actuator + "' must be front, rear or both";
    return std::nullopt;
  }
  e.actuator = *actuator;
  const std::optional<FaultKind> kind = parse_fault_kind(r.kind);
  if (!kind) {
    error = "kind '" + r.kind + "' must be ramp, offset, loss, stuck or clear";
    return std::nullopt;
  }
  e.kind = *kind;
  if (r.unit != "newton" && r.unit != "paper") {
    error = "unit '" + r.unit + "' must be newton or paper";
    return std::nullopt;
  }
  if (r.id.size() > dds::text::kId) {
    error = "id '" + r.id + "' is longer than " + std::to_string(dds::text::kId) + " characters";
    return std::nullopt;
  }
  e.value = r.value;
  if (r.unit == "paper" && (e.kind == FaultKind::Ramp || e.kind == FaultKind::Offset)) e.value *= fault_gain_n;
  e.time_s = r.at_s;
  e.id = r.id;
  FaultEvent check = e;
  check.time_s = std::max(0.0, e.time_s);
  if (const Status checked = check_fault_event(check); !checked) {
    char text[256];
    std::snprintf(text, sizeof text, "%s (value = %g, at = %g s)", checked.reason, e.value, e.time_s);
    error = text;
    return std::nullopt;
  }
  return e;
}

std::string describe(const FaultEvent& e) {
  char value[64];
  std::snprintf(value, sizeof value, "%g", e.value);
  return std::string(to_string(e.actuator)) + " " + to_string(e.kind) + " value " + value +
         (e.time_s < 0 ? " now" : " at t = " + std::to_string(e.time_s) + " s");
}

}  // namespace aftc::supervisor
