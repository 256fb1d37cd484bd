// aftc-node: several aftc nodes (plant, observer, controller) in one process over one DDS
// participant; samples between them take Fast DDS's intra-process path (no transport).
//   aftc-node --components observer,controller [common options] [--controller T] [--compensation M]
//   aftc-node --components plant,observer,controller --scenario S [--autostart ...]
//
// Threads: each node keeps its own run(stop) loop on a thread of its own. Those loops only do a
// node's housekeeping (run control, health at 10 Hz, the plant's real-time pacing by absolute
// deadlines); the loop's data path runs in the DDS callbacks, so it is the same in every layout.
// Intra-process delivery calls a reader's callback in the writer's thread, and the nodes answer
// inside their callbacks (plant -> controller -> plant ...): the loop writers whose topic has a
// reader in this process take the profile periodic_writer_composed (asynchronous publication,
// one delivery thread for the participant) instead of periodic_writer, so that a write never
// runs the next node's step inside it. That delivery thread then runs the listeners, and the
// nodes write from threads of their own, never in a callback (ordered_outbox.hpp).
#include <spdlog/spdlog.h>

#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "../common/process.hpp"
#include "../controller/controller_options.hpp"
#include "../observer/observer_options.hpp"
#include "../plant/plant_options.hpp"
#include "aftc/config/config_error.hpp"
#include "composition.hpp"

namespace aftc {
int component_main(int argc, char** argv);
}

int main(int argc, char** argv) { return aftc::component_main(argc, argv); }

namespace aftc {
namespace {

constexpr const char* kComposedProfile = "periodic_writer_composed";

struct NodeOptions {
  std::vector<std::string> components;
  plant::PlantOptions plant;
  controller::ControllerOptions controller;
};

/// Options that only make sense for a node this process does not run are refused, not ignored.
void check_options_apply(const CLI::App& cli, const node::Composition& c) {
  for (const char* flag : {"--autostart", "--timing", "--duration"}) {
    if (!c.plant && cli.count(flag) > 0) throw ConfigError(flag, flag, "", "applies to the plant, which --components does not name");
  }
  for (const char* flag : {"--controller", "--compensation"}) {
    if (!c.controller && cli.count(flag) > 0) {
      throw ConfigError(flag, flag, "", "applies to the controller, which --components does not name");
    }
  }
}

dds::ParticipantOptions node_participant_options(const app::CommonOptions& common, const node::Composition& c) {
  const std::string identity = common.security_identity.empty() ? c.default_identity() : common.security_identity;
  if (!common.security_dir.empty() && identity.empty()) {
    throw ConfigError("--security-identity", "--security-identity", "",
                      "name the identity (in " + common.security_dir + ") for the nodes " + c.name());
  }
  dds::ParticipantOptions p = app::participant_options(common, identity.empty() ? "node" : identity);
  p.name = "aftc-node " + c.name();
  // Every loop topic with a reader in this process is written asynchronously (see the top of
  // this file): a callback then only queues what it writes, so no write waits for another
  // node's lock while holding its own.
  if (c.plant && (c.controller || c.observer)) p.writer_profiles[dds::topic::kSensor] = kComposedProfile;
  if (c.controller && (c.plant || c.observer)) p.writer_profiles[dds::topic::kCommand] = kComposedProfile;
  if (c.observer && c.controller) p.writer_profiles[dds::topic::kEstimate] = kComposedProfile;
  return p;
}

/// The nodes of one process, created in the composition's order (observer, controller, plant),
/// each running its run(stop) loop on its own thread; destroyed in reverse order.
struct Nodes {
  std::unique_ptr<observer::ObserverNode> observer;
  std::unique_ptr<controller::ControllerNode> controller;
  std::unique_ptr<plant::PlantNode> plant;

  int run_all() {
    std::vector<std::function<int()>> loops;
    const auto& stop = app::stop_flag();
    if (observer) loops.emplace_back([&] { return observer->run(stop); });
    if (controller) loops.emplace_back([&] { return controller->run(stop); });
    if (plant) loops.emplace_back([&] { return plant->run(stop); });
    std::vector<int> codes(loops.size(), app::kExitOk);
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < loops.size(); ++i) {
      threads.emplace_back([&, i] {
        try {
          codes[i] = loops[i]();
        } catch (const std::exception& e) {  // a node that cannot go on stops the others too
          spdlog::error("a node stopped: {}", e.what());
          codes[i] = app::kExitFailure;
          app::request_stop();
        }
      });
    }
    for (auto& t : threads) t.join();
    int rc = app::kExitOk;
    for (const int c : codes) rc = std::max(rc, c);
    return rc;
  }
  ~Nodes() {
    plant.reset();
    controller.reset();
    observer.reset();
  }
};

int run_nodes(const app::CommonOptions& common, const NodeOptions& o, const node::Composition& c) {
  // Every configuration first (errors exit 2 before any DDS entity exists), the gains once.
  std::optional<plant::PlantNodeConfig> plant_config;
  std::optional<observer::ObserverNodeConfig> observer_config;
  std::optional<controller::ControllerNodeConfig> controller_config;
  if (c.plant) plant_config = plant::plant_node_config(common, o.plant);
  if (c.observer) observer_config = observer::observer_node_config(common);
  if (c.controller) controller_config = controller::controller_node_config(common, o.controller);
  // Several nodes: the participant's delivery thread runs their listeners, where no write may
  // happen (it could wait for a writer that waits for the delivery thread): each node writes
  // from threads of its own.
  const bool composed = static_cast<int>(c.plant) + static_cast<int>(c.observer) + static_cast<int>(c.controller) > 1;
  if (plant_config) plant_config->writes_on_own_thread = composed;
  if (observer_config) observer_config->writes_on_own_thread = composed;
  if (controller_config) controller_config->writes_on_own_thread = composed;
  std::optional<DesignResult> design;
  if (c.observer || c.controller) design = app::load_design(common, app::vehicle_config(common));
  dds::Participant participant(node_participant_options(common, c));
  Nodes nodes;
  if (observer_config) nodes.observer = std::make_unique<observer::ObserverNode>(*observer_config, *design, participant);
  if (controller_config) {
    nodes.controller = std::make_unique<controller::ControllerNode>(*controller_config, *design, participant);
  }
  if (plant_config) nodes.plant = std::make_unique<plant::PlantNode>(*plant_config, participant);
  spdlog::info("nodes up: {} in one process, domain {}, vehicle {}", c.name(), common.domain, common.vehicle_id);
  return nodes.run_all();
}

}  // namespace

int component_main(int argc, char** argv) {
  CLI::App cli{"aftc-node: several aftc nodes (plant, observer, controller) in one process over one DDS participant"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  NodeOptions o;
  cli.add_option("--components", o.components, "the nodes to run, e.g. observer,controller (plant, observer, controller)")
      ->required()
      ->delimiter(',');
  plant::add_plant_options(cli, o.plant);
  controller::add_controller_options(cli, o.controller);
  if (const int rc = app::parse(cli, argc, argv); rc >= 0) return rc;
  std::optional<node::Composition> composition;
  const int rc = app::run_guarded([&] {
    composition = node::parse_composition(o.components);
    check_options_apply(cli, *composition);
    return app::kExitOk;
  });
  if (rc != app::kExitOk) return rc;
  app::setup_logging(composition->name(), common.log_level);
  app::install_signal_handlers();
  app::apply_realtime_priority(common.rt_priority);
  return app::run_guarded([&] { return run_nodes(common, o, *composition); });
}

}  // namespace aftc
