#include "plant_options.hpp"

#include "aftc/config/config_error.hpp"

namespace aftc::plant {

void add_plant_options(CLI::App& app, PlantOptions& o) {
  app.add_flag("--autostart", o.autostart, "start a run at once, without a supervisor (live system)");
  app.add_option("--timing", o.timing, "autostart timing")->check(CLI::IsMember({"realtime", "lockstep"}));
  app.add_option("--duration", o.duration_s, "autostart run length [s] (0: until stopped, the road repeats)")
      ->check(CLI::Range(0.0, dds::kMaxRunDurationS));
}

PlantNodeConfig plant_node_config(const app::CommonOptions& common, const PlantOptions& o) {
  PlantNodeConfig config;
  if (common.scenario.empty()) {
    throw ConfigError("--scenario", "--scenario", "", "the plant needs a scenario (road, plant options)");
  }
  config.scenario = load_scenario(common.scenario);
  if (!common.config.empty()) config.scenario.vehicle = load_vehicle_config(common.config);
  config.vehicle_id = common.vehicle_id;
  config.rate_hz = app::loop_rate_hz(common, &config.scenario);
  config.autostart = o.autostart;
  config.autostart_timing = o.timing == "lockstep" ? dds::Timing::Lockstep : dds::Timing::Realtime;
  config.autostart_duration_s = o.duration_s;
  config.settings = app::component_settings(common).plant;
  return config;
}

}  // namespace aftc::plant
