// Run-time settings of the DDS components (aftc-plant, aftc-observer, aftc-controller): one
// struct per component with its defaults, read from a YAML file (deploy/config/components.yaml,
// which states the defaults) and validated on load. Pure: no DDS.
//
//   plant:      command_budget_fraction  (0.05..0.95) realtime: part of a period the plant waits
//                                        for command k after publishing sample k
//               safe_state_periods       (1..1000) realtime: periods without a command before the
//                                        actuators go to the safe state (zero force)
//               max_lag_periods          (1..100000) realtime: a plant further behind its own
//                                        schedule re-anchors it instead of catching up
//   observer:   max_bridged_samples      (0..1000) samples lost in transport that the observer
//                                        bridges by its own prediction; more restart the estimate
//   controller: estimate_stale_samples   (1..1000) realtime: an estimate older than this many
//                                        samples counts as lost (Controller I only)
//               settle_samples           (0..1000000) fresh estimates needed after a loss before
//                                        compensation acts again (none when the estimates come
//                                        back unbroken: the observer was late, not restarted)
#pragma once

#include <string>

namespace aftc {

struct PlantSettings {
  double command_budget_fraction = 0.8;
  int safe_state_periods = 5;
  int max_lag_periods = 20;
};

struct ObserverSettings {
  int max_bridged_samples = 10;
};

struct ControllerSettings {
  int estimate_stale_samples = 4;
  int settle_samples = 500;
};

struct ComponentSettings {
  PlantSettings plant;
  ObserverSettings observer;
  ControllerSettings controller;
};

/// Loads and validates the settings; absent sections and keys keep their defaults, unknown keys
/// are errors. Throws ConfigError naming the file, the field and the value.
ComponentSettings load_component_settings(const std::string& path);

}  // namespace aftc
