// aftc-supervisor: the operator's CLI and monitor (see supervisor.hpp for topics).
//
//   aftc-supervisor [common options] launch [--layout separate|ecu|single] [--autostart] [--watch]
//   aftc-supervisor [common options] run SCENARIO [--out DIR] [--timing lockstep|realtime]
//                                         [--format csv|mat|both]
//   aftc-supervisor [common options] inject --actuator front|rear|both --kind ramp|offset|loss|stuck
//                                            [--value V] [--unit newton|paper] [--at T] [--id ID]
//   aftc-supervisor [common options] clear [--actuator both]
//   aftc-supervisor [common options] mode [--controller passive|I|II] [--compensation auto|on|off]
//                                         [--speed-kmh V] [--preview on|off]
//   aftc-supervisor [common options] status | watch [--count N]
//   aftc-supervisor [common options] dashboard [--listen HOST:PORT] [--token-file F] [--read-only] [--run DIR]
// Exit codes: 0 ok, 1 failure (e.g. command rejected), 2 bad usage or input, 3 components not found in time.
#include <unistd.h>

#include <iostream>
#include <optional>

#include "aftc/dds/convert.hpp"
#include "aftc/sim/mat_recording.hpp"
#include "commands.hpp"
#include "dashboard/dashboard.hpp"
#include "fault_request.hpp"
#include "supervisor.hpp"

namespace aftc::supervisor {

const std::vector<std::string> kComponents = {"plant", "observer", "controller"};

std::string make_id(const std::string& prefix) {
  return prefix + "-" + std::to_string(getpid()) + "-" + std::to_string(dds::monotonic_ns() % 1000000000LL);
}

int not_found(const std::vector<std::string>& missing, double wait_s) {
  std::string list;
  for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
  std::fprintf(stderr, "aftc-supervisor: components not found within %.1f s: %s\n", wait_s, list.c_str());
  return app::kExitNotFound;
}

namespace {

// ---------------------------------------------------------------- inject / clear / mode
/// Sends the fault event of the options to the plant and waits for its acknowledgement.
/// `id_prefix` names a generated id (no --id).
int send_fault(const CliOptions& o, const std::string& kind, const char* id_prefix) {
  FaultRequest r;
  r.actuator = o.actuator;
  r.kind = kind;
  r.unit = o.unit;
  r.value = o.value;
  r.at_s = o.at;
  r.id = o.id;
  std::string error;
  const double gain = r.unit == "paper" ? app::vehicle_config(o.common).design.fault_gain_n : 1.0;
  std::optional<FaultEvent> event = make_fault_event(r, gain, error);
  if (!event) {
    std::fprintf(stderr, "aftc-supervisor: invalid fault: %s\n", error.c_str());
    return app::kExitUsage;
  }
  FaultEvent& e = *event;
  if (e.id.empty()) e.id = make_id(id_prefix);
  dds::Participant p(app::participant_options(o.common, "supervisor"));
  SupervisorLink link(p, o.common.vehicle_id);
  if (const auto missing = link.wait_alive({"plant"}, o.wait_s); !missing.empty()) return not_found(missing, o.wait_s);
  aftc_msgs::FaultCommand c = dds::to_fault_command(e, o.common.vehicle_id, 0);
  link.send(c);
  const bool acked = link.wait_health("plant", [&](const aftc_msgs::ComponentHealth& h) {
    return std::string(h.last_fault_command_id()) == e.id;
  }, o.timeout_s);
  if (!acked) {
    std::fprintf(stderr, "aftc-supervisor: the plant did not acknowledge fault command '%s' within %.1f s\n",
                 e.id.c_str(), o.timeout_s);
    return app::kExitNotFound;
  }
  const auto h = link.health().at("plant").msg;
  if (!h.last_fault_command_accepted()) {
    std::printf("fault command '%s' REJECTED by the plant: %s\n", e.id.c_str(), std::string(h.last_fault_command_reason()).c_str());
    return app::kExitFailure;
  }
  std::printf("fault command '%s' accepted by the plant: %s\n", e.id.c_str(), describe(e).c_str());
  deliver_before_exit(link);  // to every reader, before the participant goes away
  return app::kExitOk;
}

}  // namespace

int cmd_inject(const CliOptions& o) { return send_fault(o, o.kind, "fault"); }

int cmd_clear(const CliOptions& o) { return send_fault(o, "clear", "clear"); }

int cmd_mode(const CliOptions& o) {
  dds::Participant p(app::participant_options(o.common, "supervisor"));
  SupervisorLink link(p, o.common.vehicle_id);
  if (const auto missing = link.wait_alive({"controller"}, o.wait_s); !missing.empty()) return not_found(missing, o.wait_s);
  // --controller and --compensation are checked by CLI11 (IsMember).
  const PreviewRequest preview{o.speed_kmh / 3.6, o.preview == "on" ? 1 : o.preview == "off" ? 2 : 0};
  const ModeOutcome m =
      send_mode(link, o.common.vehicle_id, o.controller, o.compensation, make_id("mode"), o.timeout_s, preview);
  if (!m.taken) {
    std::fprintf(stderr, "aftc-supervisor: the controller did not take the mode within %.1f s\n", o.timeout_s);
    return app::kExitNotFound;
  }
  std::printf("controller now: %s, compensation %s", to_string(m.controller), to_string(m.compensation));
  if (preview.speed_m_s > 0) std::printf(", the preview believes %.1f km/h", o.speed_kmh);
  if (preview.preview != 0) std::printf(", preview %s", o.preview.c_str());
  std::printf("\n");
  deliver_before_exit(link);
  return app::kExitOk;
}

// ---------------------------------------------------------------- status / watch
int cmd_status(const CliOptions& o) {
  dds::Participant p(app::participant_options(o.common, "supervisor"));
  SupervisorLink link(p, o.common.vehicle_id);
  const auto missing = link.wait_alive(kComponents, std::min(o.wait_s, 3.0));
  if (o.json) {
    std::cout << status_json(link).dump(2) << std::endl;
  } else {
    std::cout << status_table(link) << std::flush;
  }
  return missing.empty() ? app::kExitOk : app::kExitNotFound;
}

int cmd_watch(const CliOptions& o) {
  dds::Participant p(app::participant_options(o.common, "supervisor"));
  SupervisorLink link(p, o.common.vehicle_id);
  int shown = 0;
  while (!app::stop_requested() && (o.count <= 0 || shown < o.count)) {
    if (!app::sleep_unless_stopped(1.0)) break;
    std::cout << "\033[2J\033[H" << status_table(link) << std::flush;
    ++shown;
  }
  return app::kExitOk;
}

namespace {

/// The subcommands and their options; `cli` keeps the pointers to them.
struct Subcommands {
  CLI::App *launch, *run, *inject, *clear, *mode, *status, *watch, *dashboard;
};

Subcommands add_subcommands(CLI::App& cli, CliOptions& o) {
  Subcommands sc{};
  sc.launch = cli.add_subcommand("launch", "start plant, observer and controller here and supervise them");
  sc.launch->add_option("--layout", o.layout,
                        "separate: three processes; ecu: the plant and one process of observer and controller "
                        "(aftc-node); single: one process (aftc-node)")
      ->check(CLI::IsMember({"separate", "ecu", "single"}));
  sc.launch->add_flag("--autostart", o.autostart, "the plant starts a live real-time run at once");
  sc.launch->add_flag("--watch", o.watch, "print the status table every second");
  sc.launch->add_flag("!--no-restart", o.restart, "do not restart components that exit");
  sc.run = cli.add_subcommand("run", "drive a scenario over DDS and write a run directory like aftc-sim");
  sc.run->add_option("scenario", o.run_scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  sc.run->add_option("--out", o.out_dir, "run directory (default out/<scenario>-dds)");
  sc.run->add_option("--timing", o.timing, "lockstep (deterministic) or realtime")->check(CLI::IsMember({"lockstep", "realtime"}));
  sc.run->add_option("--format", o.format, "recordings: one CSV per case, one MAT file per run (run.mat) or both")
      ->check(CLI::IsMember(kRecordingFormatNames));
  sc.inject = cli.add_subcommand("inject", "inject one actuator fault now or at a simulated time");
  sc.inject->add_option("--actuator", o.actuator, "front | rear | both");
  sc.inject->add_option("--kind", o.kind, "ramp [N/s] | offset [N] | loss [0..1] | stuck | clear")->required();
  sc.inject->add_option("--value", o.value, "slope, offset or effectiveness");
  sc.inject->add_option("--unit", o.unit, "newton or paper (x fault_gain_n)")->check(CLI::IsMember({"newton", "paper"}));
  sc.inject->add_option("--at", o.at, "simulated time [s] (default: now)");
  sc.inject->add_option("--id", o.id, "identifier (default: generated)");
  sc.clear = cli.add_subcommand("clear", "clear the faults of an actuator");
  sc.clear->add_option("--actuator", o.actuator, "front | rear | both");
  sc.clear->add_option("--at", o.at, "simulated time [s] (default: now)");
  sc.clear->add_option("--id", o.id, "identifier (default: generated)");
  sc.mode = cli.add_subcommand("mode", "switch the controller and compensation mode");
  sc.mode->add_option("--controller", o.controller, "passive | I | II")->check(CLI::IsMember({"passive", "I", "II"}));
  sc.mode->add_option("--compensation", o.compensation, "auto | on | off")->check(CLI::IsMember({"auto", "on", "off"}));
  sc.mode->add_option("--speed-kmh", o.speed_kmh, "the vehicle speed the wheelbase preview believes [km/h]")
      ->check(CLI::Range(0.1, 400.0));
  sc.mode->add_option("--preview", o.preview, "the wheelbase preview: on | off")->check(CLI::IsMember({"on", "off"}));
  sc.status = cli.add_subcommand("status", "one table: components, health, fault, estimate, compensation");
  sc.status->add_flag("--json", o.json, "print JSON instead of the table");
  sc.watch = cli.add_subcommand("watch", "the status table, live");
  sc.watch->add_option("--count", o.count, "stop after N tables (0: until Ctrl-C)");
  sc.dashboard = add_dashboard_subcommand(cli, o.dashboard);
  return sc;
}

int dispatch(const Subcommands& sc, const CliOptions& o) {
  if (sc.launch->parsed()) return cmd_launch(o);
  if (sc.run->parsed()) return cmd_run(o);
  if (sc.inject->parsed()) return cmd_inject(o);
  if (sc.clear->parsed()) return cmd_clear(o);
  if (sc.mode->parsed()) return cmd_mode(o);
  if (sc.watch->parsed()) return cmd_watch(o);
  if (sc.dashboard->parsed()) return cmd_dashboard(o);
  return cmd_status(o);
}

}  // namespace

/// The loop threads' SCHED_FIFO priority under launch unless --rt-priority says otherwise.
constexpr int kLaunchRtPriority = 50;

int supervisor_main(int argc, char** argv) {
  CLI::App cli{"aftc-supervisor: inject faults, switch modes, watch health, run scenarios over DDS"};
  CliOptions o;
  app::add_common_options(cli, o.common);
  cli.add_option("--wait", o.wait_s, "how long to wait for components [s]")->check(CLI::Range(0.1, 600.0));
  cli.add_option("--timeout", o.timeout_s, "how long to wait for acknowledgements [s]")->check(CLI::Range(0.1, 600.0));
  cli.require_subcommand(1);
  cli.fallthrough();  // common options may also follow the subcommand
  const Subcommands sc = add_subcommands(cli, o);
  if (const int rc = app::parse(cli, argc, argv); rc >= 0) return rc;
  // launch runs the loop in real time by default: SCHED_FIFO where the system permits it (each
  // component warns and falls back to normal scheduling where it does not); --rt-priority 0: normal.
  if (sc.launch->parsed() && cli.count("--rt-priority") == 0) o.common.rt_priority = kLaunchRtPriority;
  app::setup_logging("supervisor", o.common.log_level);
  app::install_signal_handlers();
  return app::run_guarded([&] { return dispatch(sc, o); });
}

}  // namespace aftc::supervisor

int main(int argc, char** argv) { return aftc::supervisor::supervisor_main(argc, argv); }
