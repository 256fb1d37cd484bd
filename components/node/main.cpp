// aftc-node: several aftc nodes (plant, observer, controller) in one process over one DDS
// participant; samples between them take Fast DDS's intra-process path (no transport).
//   aftc-node --components observer,controller [common options] [--controller T] [--compensation M]
//   aftc-node --components plant,observer,controller --scenario S [--autostart ...]
//   aftc-node --components plant,observer,controller --vehicles 1-8 --scenario S   (a fleet: each
//             vehicle its own nodes; the vehicles spread over --runner-threads, default one per
//             vehicle up to the cores, one core fewer with --rt-priority)
//
// Threads: one runner thread drives every node of a vehicle (../common/runner.hpp); a fleet's
// vehicles share the runner threads, vehicle i of the list on thread i % threads. A message
// between a vehicle's nodes is handed over in its thread (local_topic.hpp: plant step -> observer ->
// controller -> plant, no thread switch, no DDS hop) and is also written on DDS while a reader
// outside the process is matched (dashboard, monitors, other hosts); the nodes have no DDS reader on a
// topic that another node of the process writes. --rt-priority applies to the runner thread,
// not to Fast DDS's threads (docs/architecture.md, the execution model).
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

struct NodeOptions {
  std::vector<std::string> components;
  std::string vehicles;         ///< --vehicles LIST (empty: the one of --vehicle-id)
  unsigned runner_threads = 0;  ///< --runner-threads (0: one per vehicle up to the cores)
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
  return p;
}

/// The loop topics handed over between the nodes of this process: a topic is linked when this
/// process both writes and reads it.
struct Links {
  app::LocalTopic<aftc_msgs::SensorSample> sensor;
  app::LocalTopic<aftc_msgs::ForceCommand> command;
  app::LocalTopic<aftc_msgs::FaultEstimate> estimate;

  app::LocalLinks for_composition(const node::Composition& c) {
    app::LocalLinks l;
    if (c.plant && (c.observer || c.controller)) l.sensor = &sensor;
    if (c.controller && (c.plant || c.observer)) l.command = &command;
    if (c.observer && c.controller) l.estimate = &estimate;
    return l;
  }
};

/// One vehicle's nodes in this process and the topics they hand over, created in the
/// composition's order (observer, controller, plant); destroyed in reverse order.
struct VehicleNodes {
  Links links;
  std::unique_ptr<observer::ObserverNode> observer;
  std::unique_ptr<controller::ControllerNode> controller;
  std::unique_ptr<plant::PlantNode> plant;

  /// The plant first: in real time its sample starts each period, and the others answer it.
  void attach(app::Runner& runner) {
    if (plant) plant->attach(runner);
    if (controller) controller->attach(runner);
    if (observer) observer->attach(runner);
  }
  ~VehicleNodes() {
    plant.reset();
    controller.reset();
    observer.reset();
  }
};

/// The configurations of the composition's nodes, read and checked once (errors exit 2 before any
/// DDS entity exists); each vehicle gets a copy with its own id.
struct NodeConfigs {
  std::optional<plant::PlantNodeConfig> plant;
  std::optional<observer::ObserverNodeConfig> observer;
  std::optional<controller::ControllerNodeConfig> controller;
};

/// The nodes of `vehicle`.
std::unique_ptr<VehicleNodes> make_vehicle(NodeConfigs configs, unsigned vehicle, const node::Composition& c,
                                           const DesignResult* design, dds::Participant& p) {
  auto v = std::make_unique<VehicleNodes>();
  const app::LocalLinks linked = v->links.for_composition(c);
  if (configs.observer) {
    configs.observer->vehicle_id = vehicle;
    v->observer = std::make_unique<observer::ObserverNode>(*configs.observer, *design, p, linked);
  }
  if (configs.controller) {
    configs.controller->vehicle_id = vehicle;
    v->controller = std::make_unique<controller::ControllerNode>(*configs.controller, *design, p, linked);
  }
  if (configs.plant) {
    configs.plant->vehicle_id = vehicle;
    v->plant = std::make_unique<plant::PlantNode>(*configs.plant, p, linked);
  }
  return v;
}

int run_nodes(const app::CommonOptions& common, const NodeOptions& o, const node::Composition& c) {
  NodeConfigs configs;
  if (c.plant) configs.plant = plant::plant_node_config(common, o.plant);
  if (c.observer) configs.observer = observer::observer_node_config(common);
  if (c.controller) configs.controller = controller::controller_node_config(common, o.controller);
  const std::vector<unsigned> vehicles = o.vehicles.empty() ? std::vector<unsigned>{common.vehicle_id} : node::parse_vehicles(o.vehicles);
  // Each vehicle's nodes on one runner (their hand-over needs one thread); vehicles spread over
  // the runners, the first runner in this thread.
  const unsigned threads =
      node::runner_threads(o.runner_threads, vehicles.size(), std::thread::hardware_concurrency(), common.rt_priority > 0);
  std::optional<DesignResult> design;  // the gains once, for every vehicle
  if (c.observer || c.controller) design = app::load_design(common, app::vehicle_config(common));
  dds::Participant participant(node_participant_options(common, c));
  std::vector<std::unique_ptr<VehicleNodes>> fleet;
  for (const unsigned v : vehicles) fleet.push_back(make_vehicle(configs, v, c, design ? &*design : nullptr, participant));
  std::vector<std::unique_ptr<app::Runner>> runners;
  for (unsigned i = 0; i < threads; ++i) runners.push_back(std::make_unique<app::Runner>(app::stop_flag()));
  for (std::size_t i = 0; i < fleet.size(); ++i) fleet[i]->attach(*runners[i % threads]);
  spdlog::info("nodes up: {} in one process on {} runner thread{}, domain {}, vehicle{} {}", c.name(), threads,
               threads > 1 ? "s" : "", common.domain, vehicles.size() > 1 ? "s" : "",
               vehicles.size() > 1 ? o.vehicles : std::to_string(vehicles.front()));
  // --rt-priority applies to the runner threads only: the DDS threads exist already.
  std::vector<std::thread> workers;
  struct JoinAll {  // a runner that could not start stops the others and waits for them
    std::vector<std::thread>& w;
    ~JoinAll() {
      app::request_stop();
      for (auto& t : w) t.join();
    }
  } join_all{workers};
  for (unsigned i = 1; i < threads; ++i) {
    workers.emplace_back([&runners, i, priority = common.rt_priority] {
      app::apply_thread_priority(priority);
      runners[i]->run();
    });
  }
  app::apply_thread_priority(common.rt_priority);
  return runners.front()->run();  // the runners go first, then the nodes, then the participant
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
  cli.add_option("--vehicles", o.vehicles,
                 "run these vehicles' nodes, e.g. 1-8 or 1,3,5 (one set of the nodes per vehicle, one runner thread; "
                 "default: the one of --vehicle-id)")
      ->excludes("--vehicle-id");
  cli.add_option("--runner-threads", o.runner_threads,
                 "runner threads for the vehicles of --vehicles (each vehicle's nodes on one of them; "
                 "default 0: one per vehicle up to the cores, one core fewer with --rt-priority; at most 64)");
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
  return app::run_guarded([&] { return run_nodes(common, o, *composition); });
}

}  // namespace aftc
