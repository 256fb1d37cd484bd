#include "process.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <functional>
#include <memory>
#include <thread>

#include "aftc/config/config_error.hpp"
#include "aftc/design/gains_file.hpp"
#include "data_dir.hpp"

namespace aftc::app {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }
}  // namespace

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}
bool stop_requested() noexcept { return g_stop.load(); }
const std::atomic<bool>& stop_flag() noexcept { return g_stop; }
void request_stop() noexcept { g_stop.store(true); }

bool sleep_unless_stopped(double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (stop_requested()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return !stop_requested();
}

std::string default_qos_file() { return data_file("qos/aftc_qos.xml", "default QoS profiles", "--qos"); }

void add_common_options(CLI::App& app, CommonOptions& o) {
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--vehicle-id", o.vehicle_id, "vehicle id (topic key)")->check(CLI::Range(0u, 1000000u));
  app.add_option("--qos", o.qos_file, "QoS XML profiles (default: qos/aftc_qos.xml of the data directory)")
      ->check(CLI::ExistingFile);
  app.add_option("--topic-prefix", o.topic_prefix, "topic name prefix (tests use unique ones)");
  app.add_option("--config", o.config, "vehicle/design YAML")->check(CLI::ExistingFile);
  app.add_option("--gains", o.gains, "gains file from aftc-design (default: synthesize at start)")->check(CLI::ExistingFile);
  app.add_option("--scenario", o.scenario, "scenario YAML (road, faults, plant options, rate)")->check(CLI::ExistingFile);
  app.add_option("--settings", o.settings, "component settings YAML (deploy/config/components.yaml; default: built-in)")
      ->check(CLI::ExistingFile);
  app.add_option("--rate", o.rate_hz, "loop rate [Hz] (default: the scenario's rate_hz, else 1000)")
      ->check(CLI::Range(10.0, 100000.0));
  app.add_option("--rt-priority", o.rt_priority, "SCHED_FIFO priority 1-99 of the loop thread (0: normal scheduling)")
      ->check(CLI::Range(0, 99));
  app.add_option("--security", o.security_dir,
                 "run secured (DDS Security) with the files in DIR (deploy/security/make_security.sh)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--security-identity", o.security_identity,
                 "with --security: the identity (subdirectory of DIR) to use (default: the component's name)");
  app.add_option("--log-level", o.log_level, "trace|debug|info|warn|error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.footer(data_dir_description() + ". AFTC_DATA_DIR=DIR overrides it.");
}

void setup_logging(const std::string& component, const std::string& level) {
  spdlog::set_default_logger(spdlog::stderr_color_mt(component));
  spdlog::set_pattern("[%H:%M:%S.%e] [" + component + "] [%^%l%$] %v");
  spdlog::set_level(spdlog::level::from_str(level));
}

dds::ParticipantOptions participant_options(const CommonOptions& o, const std::string& component) {
  dds::ParticipantOptions p;
  p.domain_id = o.domain;
  p.qos_file = o.qos_file.empty() ? default_qos_file() : o.qos_file;
  // Which file; at debug for the supervisor: its subcommands' output is their result, their log stays quiet.
  spdlog::log(component == "supervisor" ? spdlog::level::debug : spdlog::level::info, "QoS profiles: {} ({})", p.qos_file,
              o.qos_file.empty() ? "default; data directory: " + data_dir().origin : std::string("--qos"));
  p.name = "aftc-" + component;
  p.topic_prefix = o.topic_prefix;
  p.security_dir = o.security_dir;
  p.security_identity = o.security_identity.empty() ? component : o.security_identity;
  // A listener callback that threw: its sample is dropped and counted (health callback_errors);
  // logged here, the first 10 and then every 1000th.
  auto errors = std::make_shared<std::atomic<unsigned long long>>(0);
  p.on_callback_error = [errors](const char* what) {
    const unsigned long long n = ++*errors;
    if (n <= 10 || n % 1000 == 0) spdlog::error("a received sample could not be handled and was dropped ({} so far): {}", n, what);
  };
  if (!p.security_dir.empty()) {
    // At debug for the supervisor: its subcommands' output is their result (a table, JSON), their log stays quiet.
    spdlog::log(component == "supervisor" ? spdlog::level::debug : spdlog::level::info, "DDS Security on: identity '{}' from {} (files checked before the participant is created)",
                 p.security_identity, p.security_dir);
  }
  return p;
}

VehicleConfig vehicle_config(const CommonOptions& o) {
  if (!o.config.empty()) return load_vehicle_config(o.config);
  if (!o.scenario.empty()) return load_scenario(o.scenario).vehicle;
  return VehicleConfig{};
}

RunRequest to_run_request(const aftc_msgs::RunControl& control) {
  RunRequest r;
  r.run_id = control.run_id();
  r.action = control.action();
  r.timing = control.timing();
  r.duration_s = control.duration_s();
  r.rate_hz = control.rate_hz();
  return r;
}

RunDecision decide_run_control(RunLifecycle& lifecycle, const aftc_msgs::RunControl& control) {
  RunDecision d = lifecycle.on_control(to_run_request(control));
  if (d.refused) spdlog::error("run {} refused: {}", control.run_id(), d.reason);
  return d;
}

void report_run(const RunLifecycle& lifecycle, aftc_msgs::ComponentHealth& health) {
  health.run_id(lifecycle.run_id());
  health.refused_run_id(lifecycle.refused_run_id());
  health.refusal_reason(dds::clip(lifecycle.refusal_reason(), dds::text::kRefusalReason));
}

ComponentSettings component_settings(const CommonOptions& o) {
  return o.settings.empty() ? ComponentSettings{} : load_component_settings(o.settings);
}

double loop_rate_hz(const CommonOptions& o, const Scenario* scenario) {
  if (o.rate_hz > 0) return o.rate_hz;
  return scenario ? scenario->rate_hz : 1000.0;
}

DesignResult load_design(const CommonOptions& o, const VehicleConfig& vehicle) {
  if (!o.gains.empty()) {
    DesignResult d = load_gains_for(o.gains, vehicle);
    spdlog::info("gains loaded from {} (gamma {:.4f}, observer norm {:.4f})", o.gains, d.gamma, d.observer_norm_verified);
    return d;
  }
  const auto t0 = std::chrono::steady_clock::now();  // design() is pure: timed here
  DesignResult d = design(vehicle);
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  spdlog::info("design synthesized in {:.3f} s (gamma {:.4f}, observer norm {:.4f})", elapsed_s, d.gamma,
               d.observer_norm_verified);
  return d;
}

int parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return -1;
}

int run_guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return kExitUsage;
  } catch (const DataFileError& e) {
    spdlog::error("{}", e.what());
    return kExitUsage;
  } catch (const dds::DdsError& e) {
    spdlog::error("DDS error: {}", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitFailure;
  }
}

}  // namespace aftc::app
