#include "controller_options.hpp"

#include <optional>

#include "aftc/config/config_error.hpp"

namespace aftc::controller {

void add_controller_options(CLI::App& app, ControllerOptions& o) {
  app.add_option("--controller", o.type, "controller")->check(CLI::IsMember({"passive", "I", "II"}));
  app.add_option("--compensation", o.mode, "compensation mode")->check(CLI::IsMember({"auto", "on", "off"}));
}

ControllerNodeConfig controller_node_config(const app::CommonOptions& common, const ControllerOptions& o) {
  ControllerNodeConfig config;
  config.vehicle_id = common.vehicle_id;
  std::optional<Scenario> scenario;
  if (!common.scenario.empty()) scenario = load_scenario(common.scenario);
  if (scenario) {
    config.diagnosis = scenario->diagnosis;
    config.isolation = scenario->isolation;
    config.preview = preview_for_run(*scenario);
  }
  config.rate_hz = app::loop_rate_hz(common, scenario ? &*scenario : nullptr);
  config.settings = app::component_settings(common).controller;
  const auto type = parse_controller_type(o.type);
  if (!type) throw ConfigError("--controller", "--controller", o.type, "must be passive, I or II");
  const auto mode = parse_compensation_mode(o.mode);
  if (!mode) throw ConfigError("--compensation", "--compensation", o.mode, "must be auto, on or off");
  config.type = *type;
  config.mode = *mode;
  return config;
}

}  // namespace aftc::controller
