// aftc-controller: see controller_node.hpp for topics, units and rates.
//   aftc-controller [--scenario S | --config V] [--gains G] [--domain N] [--vehicle-id V] [--qos FILE]
//                   [--rate HZ] [--controller passive|I|II] [--compensation auto|on|off]
#include <spdlog/spdlog.h>

#include "../common/process.hpp"
#include "../common/runner.hpp"
#include "controller_node.hpp"
#include "controller_options.hpp"

namespace aftc {
int component_main(int argc, char** argv);
}

int main(int argc, char** argv) { return aftc::component_main(argc, argv); }

namespace aftc {
int component_main(int argc, char** argv) {
  CLI::App cli{"aftc-controller: H-infinity Controller I + fault compensation (Controller II) over DDS"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  controller::ControllerOptions options;
  controller::add_controller_options(cli, options);
  if (const int rc = app::parse(cli, argc, argv); rc >= 0) return rc;
  app::setup_logging("controller", common.log_level);
  app::install_signal_handlers();
  return app::run_guarded([&] {
    const controller::ControllerNodeConfig config = controller::controller_node_config(common, options);
    const DesignResult design = app::load_design(common, app::vehicle_config(common));
    dds::Participant participant(app::participant_options(common, "controller"));
    controller::ControllerNode node(config, design, participant);
    spdlog::info("controller up: domain {}, vehicle {}, {} Hz, controller {}, compensation {}", common.domain,
                 common.vehicle_id, config.rate_hz, options.type, options.mode);
    app::apply_thread_priority(common.rt_priority);  // the loop thread only: the DDS threads exist already
    return node.run(app::stop_flag());
  });
}
}  // namespace aftc
