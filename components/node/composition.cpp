#include "composition.hpp"

#include <algorithm>
#include <set>
#include <sstream>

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

std::vector<unsigned> parse_vehicles(const std::string& list) {
  const auto bad = [&](const std::string& why) { return ConfigError("--vehicles", "--vehicles", list, why); };
  std::set<unsigned> ids;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    unsigned first = 0, last = 0;
    char dash = 0, extra = 0;
    std::istringstream part(item);
    if (!(part >> first)) throw bad("'" + item + "' is not a vehicle id or a range A-B");
    last = first;
    if (part >> dash && (dash != '-' || !(part >> last))) throw bad("'" + item + "' is not a vehicle id or a range A-B");
    if (part >> extra) throw bad("'" + item + "' is not a vehicle id or a range A-B");
    if (last < first) throw bad("the range '" + item + "' is empty");
    if (last - first >= 256) throw bad("more than 256 vehicles");
    for (unsigned v = first; v <= last; ++v) {
      if (!ids.insert(v).second) throw bad("vehicle " + std::to_string(v) + " is named twice");
    }
  }
  if (ids.empty()) throw bad("name at least one vehicle");
  if (ids.size() > 256) throw bad("more than 256 vehicles");
  return {ids.begin(), ids.end()};
}

unsigned runner_threads(unsigned requested, std::size_t vehicles, unsigned cores, bool fifo) {
  if (requested > 64) {
    throw ConfigError("--runner-threads", "--runner-threads", std::to_string(requested), "at most 64 runner threads");
  }
  const unsigned usable = fifo && cores > 1 ? cores - 1 : cores;
  const std::size_t wanted = requested > 0 ? requested : std::max(1u, usable);
  return static_cast<unsigned>(std::max<std::size_t>(1, std::min(wanted, vehicles)));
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
