// aftc-plant: see plant_node.hpp for topics, units and rates.
//   aftc-plant --scenario deploy/scenarios/paper-bump.yaml [--domain N] [--vehicle-id V]
//              [--qos FILE] [--rate HZ] [--autostart [--timing realtime|lockstep] [--duration S]]
#include <spdlog/spdlog.h>

#include "../common/process.hpp"
#include "../common/runner.hpp"
#include "plant_node.hpp"
#include "plant_options.hpp"

namespace aftc {
int component_main(int argc, char** argv);
}

int main(int argc, char** argv) { return aftc::component_main(argc, argv); }

namespace aftc {
int component_main(int argc, char** argv) {
  CLI::App cli{"aftc-plant: the half-car plant (CVODE), road and actuator faults over DDS"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  plant::PlantOptions options;
  plant::add_plant_options(cli, options);
  if (const int rc = app::parse(cli, argc, argv); rc >= 0) return rc;
  app::setup_logging("plant", common.log_level);
  app::install_signal_handlers();
  return app::run_guarded([&] {
    const plant::PlantNodeConfig config = plant::plant_node_config(common, options);
    dds::Participant participant(app::participant_options(common, "plant"));
    plant::PlantNode node(config, participant);
    spdlog::info("plant up: domain {}, vehicle {}, {} Hz, scenario {}", common.domain, common.vehicle_id,
                 config.rate_hz, config.scenario.name);
    app::apply_thread_priority(common.rt_priority);  // the loop thread only: the DDS threads exist already
    return node.run(app::stop_flag());
  });
}
}  // namespace aftc
