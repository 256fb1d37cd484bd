// The controller's command-line options beyond the common ones and its configuration built from
// them: shared by aftc-controller and aftc-node (components/node), so both accept the same flags.
// The gains come separately (app::load_design), loaded once per process.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "../common/process.hpp"
#include "controller_node.hpp"

namespace aftc::controller {

struct ControllerOptions {
  std::string type = "II";     ///< passive | I | II
  std::string mode = "auto";   ///< compensation auto | on | off
};

/// Adds --controller --compensation.
void add_controller_options(CLI::App& app, ControllerOptions& o);

/// Vehicle id, the scenario's diagnosis and isolation (if --scenario), the loop rate, the
/// component settings, controller type and compensation mode.
ControllerNodeConfig controller_node_config(const app::CommonOptions& common, const ControllerOptions& o);

}  // namespace aftc::controller
