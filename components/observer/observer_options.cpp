#include "observer_options.hpp"

#include <optional>

namespace aftc::observer {

ObserverNodeConfig observer_node_config(const app::CommonOptions& common) {
  ObserverNodeConfig config;
  config.vehicle_id = common.vehicle_id;
  std::optional<Scenario> scenario;
  if (!common.scenario.empty()) scenario = load_scenario(common.scenario);
  if (scenario) config.diagnosis = scenario->diagnosis;
  config.rate_hz = app::loop_rate_hz(common, scenario ? &*scenario : nullptr);
  config.settings = app::component_settings(common).observer;
  return config;
}

}  // namespace aftc::observer
