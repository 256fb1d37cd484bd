// The dashboard's control requests (JSON bodies of POST /api/inject, /api/clear, /api/mode)
// and their checks: malformed JSON, unknown fields and wrong types are refused with the reason
// (HTTP 400), before the values go through the CLI's own checks (fault_request.hpp). Pure.
#pragma once

#include <optional>
#include <string>

#include "../fault_request.hpp"

namespace aftc::supervisor::dashboard {

/// A refused request: the reason, for the page.
struct RequestError {
  std::string reason;
};

/// {"actuator": "front|rear|both", "kind": "...", "value": number, "unit": "newton|paper",
///  "at": number (< 0 or absent: now), "id": "..."}; clear: only actuator, at, id.
std::optional<FaultRequest> parse_fault_body(const std::string& body, bool clear, RequestError& error);

struct ModeRequest {
  std::string controller;    ///< passive | I | II; empty: keep
  std::string compensation;  ///< auto | on | off; empty: keep
  double speed_kmh = 0;      ///< the speed the wheelbase preview believes [km/h], in (0, 400]; 0: keep
  std::string preview;       ///< on | off; empty: keep
};

/// {"controller": "passive|I|II", "compensation": "auto|on|off", "speed_kmh": number,
///  "preview": "on|off"}: at least one of them.
std::optional<ModeRequest> parse_mode_body(const std::string& body, RequestError& error);

}  // namespace aftc::supervisor::dashboard
