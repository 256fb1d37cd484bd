// aftc-observer: see observer_node.hpp for topics, units and rates.
//   aftc-observer [--scenario S | --config V] [--gains G] [--domain N] [--vehicle-id V] [--qos FILE] [--rate HZ]
#include <spdlog/spdlog.h>

#include <optional>

#include "../common/process.hpp"
#include "aftc/config/config_error.hpp"
#include "observer_node.hpp"

namespace aftc {
int component_main(int argc, char** argv);
}

int main(int argc, char** argv) { return aftc::component_main(argc, argv); }

namespace aftc {
int component_main(int argc, char** argv) {
  CLI::App cli{"aftc-observer: the augmented H-infinity fault observer over DDS"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  if (const int rc = app::parse(cli, argc, argv); rc >= 0) return rc;
  app::setup_logging("observer", common.log_level);
  app::install_signal_handlers();
  app::apply_realtime_priority(common.rt_priority);
  return app::run_guarded([&] {
    observer::ObserverNodeConfig config;
    config.vehicle_id = common.vehicle_id;
    std::optional<Scenario> scenario;
    if (!common.scenario.empty()) scenario = load_scenario(common.scenario);
    if (scenario) config.diagnosis = scenario->diagnosis;
    config.rate_hz = app::loop_rate_hz(common, scenario ? &*scenario : nullptr);
    config.settings = app::component_settings(common).observer;
    const DesignResult design = app::load_design(common, app::vehicle_config(common));
    dds::Participant participant(app::participant_options(common, "observer"));
    observer::ObserverNode node(config, design, participant);
    spdlog::info("observer up: domain {}, vehicle {}, {} Hz", common.domain, common.vehicle_id, config.rate_hz);
    return node.run(app::stop_flag());
  });
}
}  // namespace aftc
