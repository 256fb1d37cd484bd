#include "requests.hpp"

#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "aftc/runtime/controller_core.hpp"

namespace aftc::supervisor::dashboard {

namespace {

using nlohmann::json;

/// The body as a JSON object with only `allowed` fields, or nullopt with the reason.
std::optional<json> object_body(const std::string& body, const std::set<std::string>& allowed, RequestError& error) {
  json j;
  try {
    j = json::parse(body);
  } catch (const json::parse_error& e) {
    error.reason = std::string("malformed JSON: ") + e.what();
    return std::nullopt;
  }
  if (!j.is_object()) {
    error.reason = "the body must be a JSON object";
    return std::nullopt;
  }
  for (const auto& [key, value] : j.items()) {
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      error.reason = "unknown field '" + key + "' (fields: " + list + ")";
      return std::nullopt;
    }
  }
  return j;
}

bool read_string(const json& j, const char* key, std::string& out, RequestError& error) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return true;
  if (!it->is_string()) {
    error.reason = std::string("field '") + key + "' must be a string, not " + it->dump();
    return false;
  }
  out = it->get<std::string>();
  return true;
}

bool read_number(const json& j, const char* key, double& out, RequestError& error) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return true;
  if (!it->is_number() || !std::isfinite(it->get<double>())) {
    error.reason = std::string("field '") + key + "' must be a finite number, not " + it->dump();
    return false;
  }
  out = it->get<double>();
  return true;
}

}  // namespace

std::optional<FaultRequest> parse_fault_body(const std::string& body, bool clear, RequestError& error) {
  const std::set<std::string> allowed = clear ? std::set<std::string>{"actuator", "at", "id"}
                                              : std::set<std::string>{"actuator", "kind", "value", "unit", "at", "id"};
  const auto j = object_body(body, allowed, error);
  if (!j) return std::nullopt;
  FaultRequest r;
  if (clear) r.kind = "clear";
  if (!read_string(*j, "actuator", r.actuator, error) || !read_string(*j, "kind", r.kind, error) ||
      !read_string(*j, "unit", r.unit, error) || !read_string(*j, "id", r.id, error) ||
      !read_number(*j, "value", r.value, error) || !read_number(*j, "at", r.at_s, error)) {
    return std::nullopt;
  }
  if (r.kind.empty()) {
    error.reason = "field 'kind' is required (ramp, offset, loss, stuck or clear)";
    return std::nullopt;
  }
  return r;
}

std::optional<ModeRequest> parse_mode_body(const std::string& body, RequestError& error) {
  const auto j = object_body(body, {"controller", "compensation", "speed_kmh", "preview"}, error);
  if (!j) return std::nullopt;
  ModeRequest m;
  if (!read_string(*j, "controller", m.controller, error) || !read_string(*j, "compensation", m.compensation, error) ||
      !read_number(*j, "speed_kmh", m.speed_kmh, error) || !read_string(*j, "preview", m.preview, error)) {
    return std::nullopt;
  }
  if (m.controller.empty() && m.compensation.empty() && m.speed_kmh == 0 && m.preview.empty()) {
    error.reason = "give 'controller' (passive, I, II), 'compensation' (auto, on, off), 'speed_kmh' or 'preview' (on, off)";
    return std::nullopt;
  }
  if (j->contains("speed_kmh") && !(m.speed_kmh > 0 && m.speed_kmh <= 400)) {
    error.reason = "speed_kmh " + std::to_string(m.speed_kmh) + " must be in (0, 400] km/h";
    return std::nullopt;
  }
  if (!m.preview.empty() && m.preview != "on" && m.preview != "off") {
    error.reason = "preview '" + m.preview + "' must be on or off";
    return std::nullopt;
  }
  if (!m.controller.empty() && !parse_controller_type(m.controller)) {
    error.reason = "controller '" + m.controller + "' must be passive, I or II";
    return std::nullopt;
  }
  if (!m.compensation.empty() && !parse_compensation_mode(m.compensation)) {
    error.reason = "compensation '" + m.compensation + "' must be auto, on or off";
    return std::nullopt;
  }
  return m;
}

}  // namespace aftc::supervisor::dashboard
