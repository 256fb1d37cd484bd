// The plant's command-line options beyond the common ones and its configuration built from them:
// shared by aftc-plant and aftc-node (components/node), so both accept the same flags.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "../common/process.hpp"
#include "plant_node.hpp"

namespace aftc::plant {

struct PlantOptions {
  bool autostart = false;
  std::string timing = "realtime";  ///< autostart timing: realtime | lockstep
  double duration_s = 0;            ///< autostart run length [s]; 0: until stopped
};

/// Adds --autostart --timing --duration.
void add_plant_options(CLI::App& app, PlantOptions& o);

/// The plant's configuration from the options: the scenario (required: ConfigError naming
/// --scenario), --config's vehicle in its place if given, the loop rate, the component settings.
PlantNodeConfig plant_node_config(const app::CommonOptions& common, const PlantOptions& o);

}  // namespace aftc::plant
