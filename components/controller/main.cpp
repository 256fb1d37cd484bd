// aftc-controller: see controller_node.hpp for topics, units and rates.
//   aftc-controller [--scenario S | --config V] [--gains G] [--domain N] [--vehicle-id V] [--qos FILE]
//                   [--rate HZ] [--controller passive|I|II] [--compensation auto|on|off]
#include <spdlog/spdlog.h>

#include <optional>

#include "../common/process.hpp"
#include "aftc/config/config_error.hpp"
#include "controller_node.hpp"

namespace aftc {
int component_main(int argc, char** argv);
}

int main(int argc, char** argv) { return aftc::component_main(argc, argv); }

namespace aftc {
int component_main(int argc, char** argv) {
  CLI::App cli{"aftc-controller: H-infinity Controller I + fault compensation (Controller II) over DDS"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  std::string type = "II", mode = "auto";
  cli.add_option("--controller", type, "controller")->check(CLI::IsMember({"passive", "I", "II"}));
  cli.add_option("--compensation", mode, "compensation mode")->check(CLI::IsMember({"auto", "on", "off"}));
  if (const int rc = app::parse(cli, argc, argv); rc >= 0) return rc;
  app::setup_logging("controller", common.log_level);
  app::install_signal_handlers();
  app::apply_realtime_priority(common.rt_priority);
  return app::run_guarded([&] {
    controller::ControllerNodeConfig config;
    config.vehicle_id = common.vehicle_id;
    std::optional<Scenario> scenario;
    if (!common.scenario.empty()) scenario = load_scenario(common.scenario);
    if (scenario) {
      config.diagnosis = scenario->diagnosis;
      config.isolation = scenario->isolation;
    }
    config.rate_hz = app::loop_rate_hz(common, scenario ? &*scenario : nullptr);
    config.settings = app::component_settings(common).controller;
    // Both options are checked by CLI11 (IsMember): the parses cannot fail here.
    if (const auto t = parse_controller_type(type)) config.type = *t;
    if (const auto m = parse_compensation_mode(mode)) config.mode = *m;
    const DesignResult design = app::load_design(common, app::vehicle_config(common));
    dds::Participant participant(app::participant_options(common, "controller"));
    controller::ControllerNode node(config, design, participant);
    spdlog::info("controller up: domain {}, vehicle {}, {} Hz, controller {}, compensation {}", common.domain,
                 common.vehicle_id, config.rate_hz, type, mode);
    return node.run(app::stop_flag());
  });
}
}  // namespace aftc
