// aftc-observer: see observer_node.hpp for topics, units and rates.
//   aftc-observer [--scenario S | --config V] [--gains G] [--domain N] [--vehicle-id V] [--qos FILE] [--rate HZ]
#include <spdlog/spdlog.h>

#include "../common/process.hpp"
#include "../common/runner.hpp"
#include "observer_node.hpp"
#include "observer_options.hpp"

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
  return app::run_guarded([&] {
    const observer::ObserverNodeConfig config = observer::observer_node_config(common);
    const DesignResult design = app::load_design(common, app::vehicle_config(common));
    dds::Participant participant(app::participant_options(common, "observer"));
    observer::ObserverNode node(config, design, participant);
    spdlog::info("observer up: domain {}, vehicle {}, {} Hz", common.domain, common.vehicle_id, config.rate_hz);
    app::apply_thread_priority(common.rt_priority);  // the loop thread only: the DDS threads exist already
    return node.run(app::stop_flag());
  });
}
}  // namespace aftc
