// The subcommands of aftc-supervisor (main.cpp parses the command line and calls one of them).
// Each returns the process's exit code: 0 ok, 1 failure (e.g. command rejected), 2 bad usage or
// input, 3 components not found in time, 130 interrupted.
#pragma once

#include <string>
#include <vector>

#include "../common/process.hpp"
#include "dashboard/dashboard_config.hpp"

namespace aftc::supervisor {

/// The command line of aftc-supervisor.
struct CliOptions {
  app::CommonOptions common;
  double wait_s = 20.0;     ///< bounded wait for components [s]
  double timeout_s = 5.0;   ///< acknowledgements [s]
  // inject / clear
  std::string actuator = "both", kind, unit = "newton", id;
  double value = 0, at = -1;
  // mode
  std::string controller, compensation;
  double speed_kmh = 0;     ///< the speed the wheelbase preview believes [km/h] (0: unchanged)
  std::string preview;      ///< on | off ("": unchanged)
  // run
  std::string run_scenario, out_dir, timing = "lockstep", format = "csv";
  // launch
  bool autostart = false, watch = false, restart = true;
  std::string layout = "separate";  ///< separate | ecu | single (processes: 3, 2, 1)
  // watch
  int count = 0;
  // status
  bool json = false;
  // dashboard
  dashboard::DashboardConfig dashboard;
};

/// The components a vehicle runs.
extern const std::vector<std::string> kComponents;

/// A fresh identifier "<prefix>-<pid>-<time>" for a command.
std::string make_id(const std::string& prefix);
/// Reports the components not found within `wait_s` and returns kExitNotFound.
int not_found(const std::vector<std::string>& missing, double wait_s);

int cmd_inject(const CliOptions& o);  ///< one fault event (--kind ...)
int cmd_clear(const CliOptions& o);   ///< clear the faults of --actuator
int cmd_mode(const CliOptions& o);
int cmd_status(const CliOptions& o);  ///< one table (or --json)
int cmd_watch(const CliOptions& o);   ///< the table every second
int cmd_run(const CliOptions& o);     ///< run.cpp
int cmd_launch(const CliOptions& o);  ///< launch.cpp

}  // namespace aftc::supervisor
