// Process-level helpers shared by the aftc executables: clean stop on SIGINT/SIGTERM, the
// options every component takes, loading the design (synthesize or --gains), exit codes.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <functional>
#include <string>

#include "aftc/config/component_settings.hpp"
#include "aftc/design/design.hpp"
#include "aftc/dds/participant.hpp"
#include "aftc/dds/topics.hpp"
#include "aftc/sim/scenario.hpp"
#include "run_lifecycle.hpp"

namespace aftc::app {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;     ///< bad usage or input
constexpr int kExitNotFound = 3;  ///< components not found in time

/// Installs SIGINT/SIGTERM handlers that set the stop flag.
void install_signal_handlers();
bool stop_requested() noexcept;
/// The flag the handlers set, for the nodes' run(stop): nodes read the flag they are given (a
/// test gives its own), not this process-wide one.
const std::atomic<bool>& stop_flag() noexcept;
void request_stop() noexcept;
/// Sleeps up to `seconds`, returning early (false) when a stop is requested.
bool sleep_unless_stopped(double seconds);

struct CommonOptions {
  int domain = 0;
  unsigned vehicle_id = 1;
  std::string qos_file;       ///< default: default_qos_file()
  std::string topic_prefix = "aftc";
  std::string config;         ///< vehicle YAML (default: paper Table 1)
  std::string gains;          ///< gains file (default: synthesize at start)
  std::string scenario;       ///< scenario YAML (plant: road, faults, plant options)
  std::string settings;       ///< component settings YAML (default: built-in, = deploy/config/components.yaml)
  double rate_hz = 0;         ///< --rate [Hz]; 0 (not given): the scenario's rate_hz, else 1000 (loop_rate_hz)
  std::string log_level = "info";
  int rt_priority = 0;        ///< > 0: SCHED_FIFO priority of the loop thread (needs root/CAP_SYS_NICE; runner.hpp)
  std::string security_dir;   ///< DDS Security files (deploy/security/make_security.sh); empty: unsecured
  std::string security_identity;  ///< whose certificate/permissions in security_dir (default: the component)
};

/// Adds --domain --vehicle-id --qos --topic-prefix --config --gains --scenario --settings --rate --log-level
/// --rt-priority --security --security-identity.
void add_common_options(CLI::App& app, CommonOptions& o);

/// Sets up spdlog: the log goes to stderr (stdout carries only results, e.g. the supervisor's
/// tables and JSON), level, pattern naming the component.
void setup_logging(const std::string& component, const std::string& level);

/// Participant options from the common options.
dds::ParticipantOptions participant_options(const CommonOptions& o, const std::string& component);

/// The component settings: from --settings, else the built-in defaults.
ComponentSettings component_settings(const CommonOptions& o);

/// The vehicle configuration: from --config, else --scenario's vehicle, else Table 1.
VehicleConfig vehicle_config(const CommonOptions& o);

/// The loop rate [Hz]: --rate if given, else the scenario's rate_hz (`scenario` may be null),
/// else 1000. Supervisor and components resolve it the same way, and every run control carries
/// it: a component at another rate refuses the run.
double loop_rate_hz(const CommonOptions& o, const Scenario* scenario);

/// The design: loaded from --gains (refused unless it matches the vehicle) or synthesized.
DesignResult load_design(const CommonOptions& o, const VehicleConfig& vehicle);

/// The fields of a received RunControl the run lifecycle needs.
RunRequest to_run_request(const aftc_msgs::RunControl& control);
/// The lifecycle's decision on a received run control (run_lifecycle.hpp); a refusal is logged.
RunDecision decide_run_control(RunLifecycle& lifecycle, const aftc_msgs::RunControl& control);
/// The run fields of a node's health from its lifecycle: run_id, refused_run_id, refusal_reason.
void report_run(const RunLifecycle& lifecycle, aftc_msgs::ComponentHealth& health);

/// The default QoS file: qos/aftc_qos.xml of the data directory (data_dir.hpp: $AFTC_DATA_DIR,
/// else the installation's share/aftc, else the source tree's deploy/); throws DataFileError
/// (exit 2) naming the paths tried when it is not there.
std::string default_qos_file();

/// Parses argv with CLI11; returns -1 to continue, else the exit code (help: 0, errors: 2).
int parse(CLI::App& app, int argc, char** argv);

/// Runs `body` and maps exceptions to exit codes, logging the error once (stderr): ConfigError,
/// a missing default file (DataFileError) and DDS errors (profiles, security files) -> 2,
/// others -> 1.
int run_guarded(const std::function<int()>& body);

}  // namespace aftc::app
