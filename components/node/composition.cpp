#include "composition.hpp"

#include "aftc/config/config_error.hpp"

namespace aftc::node {

std::string Composition::name() const {
  std::string n;
  for (const auto& [on, part] : {std::pair{plant, "plant"}, {observer, "observer"}, {controller, "controller"}}) {
    if (on) n += (n.empty() ? "" : "+") + std::string(part);
  }
  return n;
}

std::string Composition::default_identity() const {
  const int count = int(plant) + int(observer) + int(controller);
  if (count == 1) return name();
  if (count == 3) return "single";
  if (observer && controller) return "ecu";
  return "";
}

Composition parse_composition(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ",") + n;
  if (names.empty()) throw ConfigError("--components", "--components", list, "name at least one of plant, observer, controller");
  Composition c;
  for (const auto& n : names) {
    bool* slot = n == "plant" ? &c.plant : n == "observer" ? &c.observer : n == "controller" ? &c.controller : nullptr;
    if (!slot) throw ConfigError("--components", "--components", list, "'" + n + "' is not one of plant, observer, controller");
    if (*slot) throw ConfigError("--components", "--components", list, "'" + n + "' is named twice");
    *slot = true;
  }
  return c;
}

}  // namespace aftc::node
