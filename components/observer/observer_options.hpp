// The observer's configuration from the common options: shared by aftc-observer and aftc-node
// (components/node). The gains come separately (app::load_design), so that a process running
// observer and controller loads or synthesizes them once.
#pragma once

#include "../common/process.hpp"
#include "observer_node.hpp"

namespace aftc::observer {

/// Vehicle id, the scenario's diagnosis (if --scenario), the loop rate, the component settings.
ObserverNodeConfig observer_node_config(const app::CommonOptions& common);

}  // namespace aftc::observer
