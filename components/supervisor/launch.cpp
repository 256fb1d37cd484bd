// aftc-supervisor launch: starts plant, observer and controller on this host in the processes of
// a layout (separate: one each; ecu: the plant, and observer with controller in one aftc-node;
// single: one aftc-node), restarts the processes that exit, keeps the live fault state for
// restarted plants, and stops them on SIGINT/SIGTERM.
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include "aftc/config/config_error.hpp"
#include "aftc/dds/security.hpp"
#include "aftc/design/gains_file.hpp"
#include "commands.hpp"
#include "supervisor.hpp"

namespace aftc::supervisor {
namespace {

std::string component_binary(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path self = fs::read_symlink("/proc/self/exe").parent_path();
  for (const fs::path& candidate : {self / ("aftc-" + name), self.parent_path() / name / ("aftc-" + name)}) {
    if (fs::exists(candidate)) return candidate.string();
  }
  throw std::runtime_error("cannot find the aftc-" + name + " executable next to aftc-supervisor");
}

/// One process of a layout: an executable of one component, or aftc-node with several.
struct Process {
  std::string name;                     ///< the executable's component (plant ...) or "node"
  std::vector<std::string> components;  ///< what it runs
  std::string identity;                 ///< its DDS Security identity
};

/// The processes of a layout, in start order (the plant last).
std::vector<Process> layout_processes(const std::string& layout) {
  if (layout == "ecu") return {{"node", {"observer", "controller"}, "ecu"}, {"plant", {"plant"}, "plant"}};
  if (layout == "single") return {{"node", {"observer", "controller", "plant"}, "single"}};
  return {{"observer", {"observer"}, "observer"}, {"controller", {"controller"}, "controller"}, {"plant", {"plant"}, "plant"}};
}

struct Child {
  std::string name;
  std::vector<std::string> argv;
  pid_t pid = -1;
  int restarts = 0;
};

pid_t spawn(const Child& c) {
  std::vector<char*> args;  // built before fork: the child only calls execv
  for (const auto& a : c.argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // if the supervisor dies, its components stop too
    execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

/// Validates every input the components will read before starting any of them: nothing is
/// started half-way (bad files exit 2, naming file, field and value). Returns the scenario.
Scenario check_launch_inputs(const app::CommonOptions& c, const std::string& layout) {
  if (c.scenario.empty()) throw ConfigError("--scenario", "--scenario", "", "launch needs the scenario the plant drives");
  Scenario scenario = load_scenario(c.scenario);
  const VehicleConfig vehicle = c.config.empty() ? scenario.vehicle : load_vehicle_config(c.config);
  if (!c.gains.empty()) load_gains_for(c.gains, vehicle);
  app::component_settings(c);  // its errors name the file, the field and the value
  if (!c.security_dir.empty()) {
    for (const auto& p : layout_processes(layout)) dds::validate_security_files(dds::security_files(c.security_dir, p.identity));
  }
  return scenario;
}

/// The layout's command lines: the supervisor's common options, each process its own identity.
std::vector<Child> children_for(const CliOptions& o, const Scenario& scenario) {
  const app::CommonOptions& c = o.common;
  std::vector<std::string> shared = {"--domain", std::to_string(c.domain), "--vehicle-id", std::to_string(c.vehicle_id),
                                     "--rt-priority", std::to_string(c.rt_priority),
                                     "--topic-prefix", c.topic_prefix, "--rate", std::to_string(app::loop_rate_hz(c, &scenario)),
                                     "--scenario", c.scenario, "--log-level", c.log_level};
  if (!c.qos_file.empty()) shared.insert(shared.end(), {"--qos", c.qos_file});
  if (!c.gains.empty()) shared.insert(shared.end(), {"--gains", c.gains});
  if (!c.security_dir.empty()) shared.insert(shared.end(), {"--security", c.security_dir});  // each its own identity
  if (!c.config.empty()) shared.insert(shared.end(), {"--config", c.config});
  if (!c.settings.empty()) shared.insert(shared.end(), {"--settings", c.settings});
  std::vector<Child> children;
  for (const Process& p : layout_processes(o.layout)) {
    Child ch;
    ch.argv = {component_binary(p.name)};
    if (p.name == "node") {
      std::string list;
      for (const auto& c : p.components) list += (list.empty() ? "" : ",") + c;
      ch.argv.insert(ch.argv.end(), {"--components", list});
    }
    ch.name = p.name == "node" ? "aftc-node " + ch.argv.back() : p.name;
    ch.argv.insert(ch.argv.end(), shared.begin(), shared.end());
    const bool has_plant = std::find(p.components.begin(), p.components.end(), "plant") != p.components.end();
    if (has_plant && o.autostart) ch.argv.push_back("--autostart");
    children.push_back(ch);
  }
  return children;
}

/// Restarts a component that exited (up to 10 times, unless --no-restart).
void reap_and_restart(Child& ch, bool restart) {
  int status = 0;
  if (ch.pid <= 0 || waitpid(ch.pid, &status, WNOHANG) != ch.pid) return;
  spdlog::warn("{} (pid {}) exited ({}{})", ch.name, ch.pid, WIFSIGNALED(status) ? "signal " : "code ",
               WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status));
  ch.pid = -1;
  if (restart && ch.restarts < 10) {
    ++ch.restarts;
    ch.pid = spawn(ch);
    spdlog::info("restarted {} (pid {}, restart {})", ch.name, ch.pid, ch.restarts);
  }
}

/// SIGTERM to each, SIGKILL to those still running after 5 s.
void stop_children(std::vector<Child>& children) {
  spdlog::info("stopping the components");
  for (auto& ch : children) if (ch.pid > 0) kill(ch.pid, SIGTERM);
  const auto start = std::chrono::steady_clock::now();
  const auto end = start + std::chrono::seconds(5);
  for (auto& ch : children) {
    while (ch.pid > 0) {
      int status = 0;
      if (waitpid(ch.pid, &status, WNOHANG) == ch.pid) {
        const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start);
        spdlog::info("{} stopped {} ms after SIGTERM", ch.name, ms.count());
        ch.pid = -1;
      } else if (std::chrono::steady_clock::now() > end) {
        spdlog::warn("{} did not stop in time: killing it", ch.name);
        kill(ch.pid, SIGKILL);
        waitpid(ch.pid, &status, 0);
        ch.pid = -1;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
  }
}

}  // namespace

int cmd_launch(const CliOptions& o) {
  const Scenario scenario = check_launch_inputs(o.common, o.layout);
  dds::Participant p(app::participant_options(o.common, "supervisor"));  // the QoS file loads
  std::vector<Child> children = children_for(o, scenario);
  LinkOptions link_options;
  link_options.keep_fault_state = true;
  SupervisorLink link(p, o.common.vehicle_id, link_options);
  for (auto& ch : children) {
    ch.pid = spawn(ch);
    spdlog::info("started {} (pid {})", ch.name, ch.pid);
  }
  const auto missing = link.wait_alive(kComponents, o.wait_s);
  if (!missing.empty()) spdlog::warn("not all components up after {} s", o.wait_s);
  auto last_table = std::chrono::steady_clock::now();
  while (!app::stop_requested()) {
    for (auto& ch : children) reap_and_restart(ch, o.restart);
    link.republish_fault_state();
    if (o.watch && std::chrono::steady_clock::now() - last_table > std::chrono::seconds(1)) {
      std::cout << status_table(link) << std::flush;
      last_table = std::chrono::steady_clock::now();
    }
    app::sleep_unless_stopped(0.05);
  }
  stop_children(children);
  return app::kExitOk;
}

}  // namespace aftc::supervisor
