// aftc-supervisor: the operator's CLI and monitor (see supervisor.hpp for topics).
//
//   aftc-supervisor [common options] launch [--autostart] [--watch]
//   aftc-supervisor [common options] run SCENARIO [--out DIR] [--timing lockstep|realtime]
//   aftc-supervisor [common options] inject --actuator front|rear|both --kind ramp|offset|loss|stuck
//                                            [--value V] [--unit newton|paper] [--at T] [--id ID]
//   aftc-supervisor [common options] clear [--actuator both]
//   aftc-supervisor [common options] mode [--controller passive|I|II] [--compensation auto|on|off]
//   aftc-supervisor [common options] status | watch [--count N]
// Exit codes: 0 ok, 1 failure (e.g. command rejected), 2 bad usage or input, 3 components not found in time.
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "../common/process.hpp"
#include "aftc/config/config_error.hpp"
#include "aftc/dds/security.hpp"
#include "aftc/design/gains_file.hpp"
#include "aftc/sim/run_report.hpp"
#include "supervisor.hpp"

namespace aftc {
namespace {

const std::vector<std::string> kComponents = {"plant", "observer", "controller"};

struct Options {
  app::CommonOptions common;
  double wait_s = 20.0;     // bounded wait for components
  double timeout_s = 5.0;   // acknowledgements
  // inject
  std::string actuator = "both", kind, unit = "newton", id;
  double value = 0, at = -1;
  // mode
  std::string controller, compensation;
  // run
  std::string run_scenario, out_dir, timing = "lockstep";
  // launch
  bool autostart = false, watch = false, restart = true;
  // watch
  int count = 0;
  bool json = false;
};

std::string make_id(const std::string& prefix) {
  return prefix + "-" + std::to_string(getpid()) + "-" + std::to_string(dds::monotonic_ns() % 1000000000LL);
}

int not_found(const std::vector<std::string>& missing, double wait_s) {
  std::string list;
  for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
  std::fprintf(stderr, "aftc-supervisor: components not found within %.1f s: %s\n", wait_s, list.c_str());
  return app::kExitNotFound;
}

// ---------------------------------------------------------------- inject / clear / mode
int cmd_inject(const Options& o, bool clear) {
  FaultEvent e;
  const std::optional<Actuator> actuator = parse_actuator(o.actuator);
  if (!actuator) {
    std::fprintf(stderr, "aftc-supervisor: --actuator '%s' must be front, rear or both\n", o.actuator.c_str());
    return app::kExitUsage;
  }
  e.actuator = *actuator;
  const std::optional<FaultKind> kind = clear ? FaultKind::Clear : parse_fault_kind(o.kind);
  if (!kind) {
    std::fprintf(stderr, "aftc-supervisor: --kind '%s' must be ramp, offset, loss, stuck or clear\n", o.kind.c_str());
    return app::kExitUsage;
  }
  e.kind = *kind;
  e.value = o.value;
  if (o.unit == "paper" && (e.kind == FaultKind::Ramp || e.kind == FaultKind::Offset)) {
    e.value *= app::vehicle_config(o.common).design.fault_gain_n;
  }
  e.time_s = o.at;
  FaultEvent check = e;
  check.time_s = std::max(0.0, e.time_s);
  if (const Status checked = check_fault_event(check); !checked) {
    std::fprintf(stderr, "aftc-supervisor: invalid fault: %s (value = %g, at = %g s)\n", checked.reason, e.value, e.time_s);
    return app::kExitUsage;
  }
  e.id = o.id.empty() ? make_id(clear ? "clear" : "fault") : o.id;
  dds::Participant p(app::participant_options(o.common, "supervisor"));
  supervisor::SupervisorLink link(p, o.common.vehicle_id, false, false);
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
  std::printf("fault command '%s' accepted by the plant: %s %s value %g%s\n", e.id.c_str(), to_string(e.actuator),
              to_string(e.kind), e.value, e.time_s < 0 ? " now" : (" at t = " + std::to_string(e.time_s) + " s").c_str());
  // Let DDS deliver our reliable sample to every reader before the participant goes away.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return app::kExitOk;
}

int cmd_mode(const Options& o) {
  ControllerType t = ControllerType::II;
  CompensationMode m = CompensationMode::Auto;
  dds::Participant p(app::participant_options(o.common, "supervisor"));
  supervisor::SupervisorLink link(p, o.common.vehicle_id, false, false);
  if (const auto missing = link.wait_alive({"controller"}, o.wait_s); !missing.empty()) return not_found(missing, o.wait_s);
  const auto current = link.health().at("controller").msg;
  dds::from_wire(current.controller_type(), t);
  dds::from_wire(current.compensation_mode(), m);
  // --controller and --compensation are checked by CLI11 (IsMember): the parses cannot fail.
  if (const auto parsed = parse_controller_type(o.controller)) t = *parsed;
  if (const auto parsed = parse_compensation_mode(o.compensation)) m = *parsed;
  aftc_msgs::ModeCommand cmd;
  cmd.vehicle_id(o.common.vehicle_id);
  cmd.id(make_id("mode"));
  cmd.controller_type(dds::to_wire(t));
  cmd.compensation_mode(dds::to_wire(m));
  link.send(cmd);
  const bool ok = link.wait_health("controller", [&](const aftc_msgs::ComponentHealth& h) {
    return h.controller_type() == dds::to_wire(t) && h.compensation_mode() == dds::to_wire(m);
  }, o.timeout_s);
  if (!ok) {
    std::fprintf(stderr, "aftc-supervisor: the controller did not take the mode within %.1f s\n", o.timeout_s);
    return app::kExitNotFound;
  }
  std::printf("controller now: %s, compensation %s\n", to_string(t), to_string(m));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return app::kExitOk;
}

// ---------------------------------------------------------------- status / watch
int cmd_status(const Options& o, bool watch) {
  dds::Participant p(app::participant_options(o.common, "supervisor"));
  supervisor::SupervisorLink link(p, o.common.vehicle_id, false, false);
  if (!watch) {
    const auto missing = link.wait_alive(kComponents, std::min(o.wait_s, 3.0));
    if (o.json) {
      std::cout << supervisor::status_json(link).dump(2) << std::endl;
    } else {
      std::cout << supervisor::status_table(link) << std::flush;
    }
    return missing.empty() ? app::kExitOk : app::kExitNotFound;
  }
  int shown = 0;
  while (!app::stop_requested() && (o.count <= 0 || shown < o.count)) {
    if (!app::sleep_unless_stopped(1.0)) break;
    std::cout << "\033[2J\033[H" << supervisor::status_table(link) << std::flush;
    ++shown;
  }
  return app::kExitOk;
}

// ---------------------------------------------------------------- run
int cmd_run(const Options& o) {
  Scenario s = load_scenario(o.run_scenario);
  if (o.common.rate_hz > 0) {  // --rate given: it overrides the scenario's rate_hz (and a record rate equal to it)
    if (s.record_rate_hz == s.rate_hz) s.record_rate_hz = o.common.rate_hz;
    s.rate_hz = o.common.rate_hz;
  }
  if (std::abs(s.record_rate_hz - s.rate_hz) > 1e-9) {
    throw ConfigError(o.run_scenario, "record_rate_hz", std::to_string(s.record_rate_hz),
                      "a run over DDS records one sample per loop period: record_rate_hz must equal rate_hz");
  }
  if (s.time_mode != TimeMode::Sampled) {
    throw ConfigError(o.run_scenario, "time_mode", to_string(s.time_mode), "a run over DDS is sampled");
  }
  app::CommonOptions common = o.common;
  // --config wins over the scenario's vehicle, as for the components that `launch` starts.
  const DesignResult design = app::load_design(common, common.config.empty() ? s.vehicle : load_vehicle_config(common.config));
  const std::string out_dir = o.out_dir.empty() ? "out/" + s.name + "-dds" : o.out_dir;
  std::filesystem::create_directories(out_dir);

  dds::Participant p(app::participant_options(o.common, "supervisor"));
  supervisor::SupervisorLink link(p, o.common.vehicle_id, true, false);
  if (const auto missing = link.wait_alive(kComponents, o.wait_s); !missing.empty()) return not_found(missing, o.wait_s);
  const long long match_end = dds::monotonic_ns() + static_cast<long long>(o.wait_s * 1e9);
  while ((link.run_control_matched() < 3 || link.fault_matched() < 1) && dds::monotonic_ns() < match_end) {
    if (!app::sleep_unless_stopped(0.02)) return app::kExitFailure;
  }
  if (link.run_control_matched() < 3) return not_found({"run_control readers"}, o.wait_s);
  // Every data path matched before the first case (secure matching takes up to seconds, and a
  // lockstep sample written before its reader matched is never delivered). A component whose
  // readers still lack writers after --wait is reported, and the run goes on.
  for (const auto& comp : kComponents) {
    const double left = std::max(0.1, (match_end - dds::monotonic_ns()) * 1e-9);
    if (!link.wait_health(comp, [](const aftc_msgs::ComponentHealth& h) { return h.unmatched_readers() == 0; }, left)) {
      spdlog::warn("{}: {} data reader(s) still without a writer after {:.1f} s; running anyway", comp,
                   link.health().at(comp).msg.unmatched_readers(), o.wait_s);
    }
  }

  const bool lockstep = o.timing == "lockstep";
  const unsigned base = static_cast<unsigned>((std::time(nullptr) % 400000) * 10000);
  const auto expected = static_cast<std::size_t>(std::llround(s.duration_s * s.rate_hz));
  std::vector<CaseResult> results;
  nlohmann::ordered_json transport = nlohmann::ordered_json::array();
  const auto t_start = std::chrono::steady_clock::now();
  int rc = app::kExitOk;
  int retries = 0;
  for (std::size_t i = 0; i < s.cases.size() && !app::stop_requested(); ++i) {
    const SimCase& c = s.cases[i];
    // A lockstep case that stalls (no progress for 10 s) is run once more from scratch with a new
    // run id: lockstep is deterministic, so the result is the same; the retry is reported.
    for (int attempt = 0; attempt < (lockstep ? 2 : 1); ++attempt) {
    const unsigned run_id = base + static_cast<unsigned>(i) * 10 + static_cast<unsigned>(attempt) + 1;
    // 1. The case's fault schedule, acknowledged by the plant.
    if (c.fault) {
      for (std::size_t j = 0; j < s.faults.size(); ++j) {
        FaultEvent e = s.faults[j];
        e.id = "r" + std::to_string(run_id) + "-e" + std::to_string(j);
        aftc_msgs::FaultCommand fc = dds::to_fault_command(e, o.common.vehicle_id, run_id);
        link.send(fc);
        const bool acked = link.wait_health("plant", [&](const aftc_msgs::ComponentHealth& h) {
          return std::string(h.last_fault_command_id()) == e.id;
        }, o.timeout_s);
        if (!acked) {
          std::fprintf(stderr, "aftc-supervisor: plant did not acknowledge fault event %zu of case %s\n", j, c.name.c_str());
          return app::kExitNotFound;
        }
      }
    }
    // 2. Prepare, wait until all three are ready for this run.
    aftc_msgs::RunControl rcmsg;
    rcmsg.vehicle_id(o.common.vehicle_id);
    rcmsg.run_id(run_id);
    rcmsg.action(static_cast<unsigned char>(dds::RunAction::Prepare));
    rcmsg.timing(lockstep ? 1 : 0);
    rcmsg.duration_s(s.duration_s);
    rcmsg.case_name(c.name);
    rcmsg.controller_type(dds::to_wire(c.controller));
    rcmsg.compensation_mode(dds::to_wire(c.compensation));
    rcmsg.rate_hz(s.rate_hz);
    link.send(rcmsg);
    for (const auto& comp : kComponents) {
      const bool answered = link.wait_health(comp, [&](const aftc_msgs::ComponentHealth& h) {
        return h.run_id() == run_id || h.refused_run_id() == run_id;
      }, o.timeout_s);
      if (answered && link.health().at(comp).msg.refused_run_id() == run_id) {
        std::fprintf(stderr, "aftc-supervisor: %s refused case %s: %s\n", comp.c_str(), c.name.c_str(),
                     std::string(link.health().at(comp).msg.refusal_reason()).c_str());
        rcmsg.action(static_cast<unsigned char>(dds::RunAction::Stop));  // the others prepared it: undo
        link.send(rcmsg);
        return app::kExitUsage;
      }
      if (!answered) {
        std::fprintf(stderr, "aftc-supervisor: %s did not get ready for case %s within %.1f s\n", comp.c_str(),
                     c.name.c_str(), o.timeout_s);
        return app::kExitNotFound;
      }
    }
    // 3. Start and record.
    link.start_recording(run_id);
    rcmsg.action(static_cast<unsigned char>(dds::RunAction::Start));
    link.send(rcmsg);
    const auto t_case = std::chrono::steady_clock::now();
    // Record while it runs: the case's CSV grows in chunks flushed every 100 ms, so that a killed
    // supervisor leaves a valid prefix (at most a torn last line, which readers drop).
    const std::string csv_path = out_dir + "/" + c.name + ".csv";
    bool complete = false;
    {
      std::ofstream csv(csv_path, std::ios::trunc);
      if (!csv) throw std::runtime_error("cannot write " + csv_path);
      csv << csv_header() << '\n';
      unsigned long long next = 0;
      std::vector<aftc_msgs::PlantTruth> chunk;
      while (true) {
        chunk.clear();
        const bool alive = link.poll_contiguous(next, 0.1, lockstep ? 10.0 : 2.0, chunk);
        for (const auto& m : chunk) csv << csv_line(supervisor::to_record(m, design.config.design.fault_gain_n)) << '\n';
        csv.flush();
        if (link.recorded() >= expected) {
          complete = true;
          break;
        }
        if (!alive) break;
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_case).count();
    auto truth = link.take_truth();
    supervisor::TransportStats stats;
    CaseResult result;
    result.sim_case = c;
    result.records = supervisor::to_records(truth, design.config.design.fault_gain_n, expected, stats);
    result.metrics = compute_metrics(result.records, s.record_rate_hz);
    if (!complete) {
      std::fprintf(stderr, "aftc-supervisor: case %s incomplete: %zu of %zu samples recorded (run %u)\n",
                   c.name.c_str(), result.records.size(), expected, run_id);
      if (lockstep && attempt == 0 && !app::stop_requested()) {
        ++retries;
        std::fprintf(stderr, "aftc-supervisor: lockstep stalled at sample %zu: running case %s again\n",
                     result.records.size(), c.name.c_str());
        continue;
      }
      result.status = -300;
      rc = app::kExitFailure;
    }
    write_case_csv(csv_path, result.records);  // the final, complete file (atomic)
    const auto h = link.health();
    transport.push_back({{"case", c.name},
                         {"samples", stats.samples},
                         {"missing_samples", stats.missing_truth},
                         {"late_commands", stats.late_commands},
                         // The plant's own real-time misses (its health at the end of the case):
                         // samples it published late, times it re-anchored its schedule.
                         {"plant_late_samples", h.count("plant") ? h.at("plant").msg.late_samples() : 0},
                         {"plant_schedule_overruns", h.count("plant") ? h.at("plant").msg.schedule_overruns() : 0},
                         {"wall_s", wall},
                         {"steps_per_s", stats.samples / std::max(1e-9, wall)},
                         {"sensor_to_command_us", {{"p50", stats.sensor_to_command_us.p50},
                                                   {"p99", stats.sensor_to_command_us.p99},
                                                   {"p999", stats.sensor_to_command_us.p999},
                                                   {"max", stats.sensor_to_command_us.max}}},
                         {"deadline_missed", {{"plant_reader", h.count("plant") ? h.at("plant").msg.deadline_missed_reader() : 0},
                                              {"plant_writer", h.count("plant") ? h.at("plant").msg.deadline_missed_writer() : 0},
                                              {"controller_reader", h.count("controller") ? h.at("controller").msg.deadline_missed_reader() : 0},
                                              {"observer_reader", h.count("observer") ? h.at("observer").msg.deadline_missed_reader() : 0}}}});
    std::printf("case %-16s %zu samples in %.2f s (%.0f steps/s), %zu late commands, latency p50 %.0f us p99 %.0f us\n",
                c.name.c_str(), stats.samples, wall, stats.samples / std::max(1e-9, wall), stats.late_commands,
                stats.sensor_to_command_us.p50, stats.sensor_to_command_us.p99);
    std::fflush(stdout);
    results.push_back(std::move(result));
    // report.json after every case (atomically): a killed supervisor keeps the finished cases.
    auto partial = make_report(s, design, results,
                               std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
    partial["transport"] = {{"timing", o.timing}, {"domain", o.common.domain}, {"cases", transport}};
    write_file_atomically(out_dir + "/report.json", partial.dump(2) + "\n");
    break;
    }
    if (!results.empty() && results.back().status != 0) break;
  }
  aftc_msgs::RunControl stop;
  stop.vehicle_id(o.common.vehicle_id);
  stop.action(static_cast<unsigned char>(dds::RunAction::Stop));
  link.send(stop);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  auto report = make_report(s, design, results, elapsed);
  report["transport"] = {{"timing", o.timing}, {"domain", o.common.domain}, {"lockstep_retries", retries},
                         {"cases", transport}};
  write_file_atomically(out_dir + "/report.json", report.dump(2) + "\n");
  if (app::stop_requested()) {
    std::fprintf(stderr, "aftc-supervisor: interrupted; %zu case(s) written to %s\n", results.size(), out_dir.c_str());
    rc = 130;
  }
  print_tables(std::cout, s, results);
  std::cout << "\nrun directory " << out_dir << "\n";
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return rc;
}

// ---------------------------------------------------------------- launch
std::string component_binary(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path self = fs::read_symlink("/proc/self/exe").parent_path();
  for (const fs::path& candidate : {self / ("aftc-" + name), self.parent_path() / name / ("aftc-" + name)}) {
    if (fs::exists(candidate)) return candidate.string();
  }
  throw std::runtime_error("cannot find the aftc-" + name + " executable next to aftc-supervisor");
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

int cmd_launch(const Options& o) {
  const app::CommonOptions& c = o.common;
  if (c.scenario.empty()) throw ConfigError("--scenario", "--scenario", "", "launch needs the scenario the plant drives");
  // Validate every input the components will read before starting any of them: nothing is
  // started half-way (bad files exit 2 here, naming file, field and value).
  const Scenario scenario = load_scenario(c.scenario);
  const VehicleConfig vehicle = c.config.empty() ? scenario.vehicle : load_vehicle_config(c.config);
  if (!c.gains.empty()) load_gains_for(c.gains, vehicle);
  app::component_settings(c);  // its errors name the file, the field and the value
  if (!c.security_dir.empty()) {
    for (const auto& name : kComponents) dds::validate_security_files(dds::security_files(c.security_dir, name));
  }
  dds::Participant p(app::participant_options(o.common, "supervisor"));  // the QoS file loads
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
  for (const auto& name : {"observer", "controller", "plant"}) {
    Child ch;
    ch.name = name;
    ch.argv = {component_binary(name)};
    ch.argv.insert(ch.argv.end(), shared.begin(), shared.end());
    if (ch.name == "plant" && o.autostart) ch.argv.push_back("--autostart");
    children.push_back(ch);
  }
  supervisor::SupervisorLink link(p, o.common.vehicle_id, false, true);
  for (auto& ch : children) {
    ch.pid = spawn(ch);
    spdlog::info("started {} (pid {})", ch.name, ch.pid);
  }
  const auto missing = link.wait_alive(kComponents, o.wait_s);
  if (!missing.empty()) spdlog::warn("not all components up after {} s", o.wait_s);
  auto last_table = std::chrono::steady_clock::now();
  while (!app::stop_requested()) {
    for (auto& ch : children) {
      int status = 0;
      if (ch.pid > 0 && waitpid(ch.pid, &status, WNOHANG) == ch.pid) {
        spdlog::warn("{} (pid {}) exited ({}{})", ch.name, ch.pid, WIFSIGNALED(status) ? "signal " : "code ",
                     WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status));
        ch.pid = -1;
        if (o.restart && ch.restarts < 10) {
          ++ch.restarts;
          ch.pid = spawn(ch);
          spdlog::info("restarted {} (pid {}, restart {})", ch.name, ch.pid, ch.restarts);
        }
      }
    }
    link.republish_fault_state();
    if (o.watch && std::chrono::steady_clock::now() - last_table > std::chrono::seconds(1)) {
      std::cout << supervisor::status_table(link) << std::flush;
      last_table = std::chrono::steady_clock::now();
    }
    app::sleep_unless_stopped(0.05);
  }
  spdlog::info("stopping the components");
  for (auto& ch : children) if (ch.pid > 0) kill(ch.pid, SIGTERM);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (auto& ch : children) {
    while (ch.pid > 0) {
      int status = 0;
      if (waitpid(ch.pid, &status, WNOHANG) == ch.pid) {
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
  return app::kExitOk;
}

}  // namespace

int supervisor_main(int argc, char** argv) {
  CLI::App cli{"aftc-supervisor: inject faults, switch modes, watch health, run scenarios over DDS"};
  Options o;
  app::add_common_options(cli, o.common);
  cli.add_option("--wait", o.wait_s, "how long to wait for components [s]")->check(CLI::Range(0.1, 600.0));
  cli.add_option("--timeout", o.timeout_s, "how long to wait for acknowledgements [s]")->check(CLI::Range(0.1, 600.0));
  cli.require_subcommand(1);
  cli.fallthrough();  // common options may also follow the subcommand
  auto* launch = cli.add_subcommand("launch", "start plant, observer and controller here and supervise them");
  launch->add_flag("--autostart", o.autostart, "the plant starts a live real-time run at once");
  launch->add_flag("--watch", o.watch, "print the status table every second");
  launch->add_flag("!--no-restart", o.restart, "do not restart components that exit");
  auto* run = cli.add_subcommand("run", "drive a scenario over DDS and write a run directory like aftc-sim");
  run->add_option("scenario", o.run_scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  run->add_option("--out", o.out_dir, "run directory (default out/<scenario>-dds)");
  run->add_option("--timing", o.timing, "lockstep (deterministic) or realtime")->check(CLI::IsMember({"lockstep", "realtime"}));
  auto* inject = cli.add_subcommand("inject", "inject one actuator fault now or at a simulated time");
  inject->add_option("--actuator", o.actuator, "front | rear | both");
  inject->add_option("--kind", o.kind, "ramp [N/s] | offset [N] | loss [0..1] | stuck | clear")->required();
  inject->add_option("--value", o.value, "slope, offset or effectiveness");
  inject->add_option("--unit", o.unit, "newton or paper (x fault_gain_n)")->check(CLI::IsMember({"newton", "paper"}));
  inject->add_option("--at", o.at, "simulated time [s] (default: now)");
  inject->add_option("--id", o.id, "identifier (default: generated)");
  auto* clear = cli.add_subcommand("clear", "clear the faults of an actuator");
  clear->add_option("--actuator", o.actuator, "front | rear | both");
  clear->add_option("--at", o.at, "simulated time [s] (default: now)");
  clear->add_option("--id", o.id, "identifier (default: generated)");
  auto* mode = cli.add_subcommand("mode", "switch the controller and compensation mode");
  mode->add_option("--controller", o.controller, "passive | I | II")->check(CLI::IsMember({"passive", "I", "II"}));
  mode->add_option("--compensation", o.compensation, "auto | on | off")->check(CLI::IsMember({"auto", "on", "off"}));
  auto* status = cli.add_subcommand("status", "one table: components, health, fault, estimate, compensation");
  status->add_flag("--json", o.json, "print JSON instead of the table");
  auto* watch = cli.add_subcommand("watch", "the status table, live");
  watch->add_option("--count", o.count, "stop after N tables (0: until Ctrl-C)");
  if (const int rc = app::parse(cli, argc, argv); rc >= 0) return rc;
  app::setup_logging("supervisor", o.common.log_level);
  app::install_signal_handlers();
  return app::run_guarded("supervisor", [&]() -> int {
    if (launch->parsed()) return cmd_launch(o);
    if (run->parsed()) return cmd_run(o);
    if (inject->parsed()) return cmd_inject(o, false);
    if (clear->parsed()) return cmd_inject(o, true);
    if (mode->parsed()) return cmd_mode(o);
    if (watch->parsed()) return cmd_status(o, true);
    return cmd_status(o, false);
  });
}

}  // namespace aftc

int main(int argc, char** argv) { return aftc::supervisor_main(argc, argv); }
