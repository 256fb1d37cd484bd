// aftc-plant: see plant_node.hpp for topics, units and rates.
//   aftc-plant --scenario deploy/scenarios/paper-bump.yaml [--domain N] [--vehicle-id V]
//              [--qos FILE] [--rate HZ] [--autostart [--timing realtime|lockstep] [--duration S]]
#include <spdlog/spdlog.h>

#include "../common/process.hpp"
#include "aftc/config/config_error.hpp"
#include "plant_node.hpp"

namespace aftc {
int component_main(int argc, char** argv);
}

int main(int argc, char** argv) { return aftc::component_main(argc, argv); }

namespace aftc {
int component_main(int argc, char** argv) {
  CLI::App cli{"aftc-plant: the half-car plant (CVODE), road and actuator faults over DDS"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  bool autostart = false;
  std::string timing = "realtime";
  double duration = 0;
  cli.add_flag("--autostart", autostart, "start a run at once, without a supervisor (live system)");
  cli.add_option("--timing", timing, "autostart timing")->check(CLI::IsMember({"realtime", "lockstep"}));
  cli.add_option("--duration", duration, "autostart run length [s] (0: until stopped, the road repeats)")
      ->check(CLI::Range(0.0, dds::kMaxRunDurationS));
  if (const int rc = app::parse(cli, argc, argv); rc >= 0) return rc;
  app::setup_logging("plant", common.log_level);
  app::install_signal_handlers();
  app::apply_realtime_priority(common.rt_priority);
  return app::run_guarded([&] {
    plant::PlantNodeConfig config;
    if (common.scenario.empty()) {
      throw ConfigError("--scenario", "--scenario", "", "the plant needs a scenario (road, plant options)");
    }
    config.scenario = load_scenario(common.scenario);
    if (!common.config.empty()) config.scenario.vehicle = load_vehicle_config(common.config);
    config.vehicle_id = common.vehicle_id;
    config.rate_hz = app::loop_rate_hz(common, &config.scenario);
    config.autostart = autostart;
    config.autostart_timing = timing == "lockstep" ? dds::Timing::Lockstep : dds::Timing::Realtime;
    config.autostart_duration_s = duration;
    config.settings = app::component_settings(common).plant;
    dds::Participant participant(app::participant_options(common, "plant"));
    plant::PlantNode node(config, participant);
    spdlog::info("plant up: domain {}, vehicle {}, {} Hz, scenario {}", common.domain, common.vehicle_id,
                 config.rate_hz, config.scenario.name);
    return node.run(app::stop_flag());
  });
}
}  // namespace aftc
