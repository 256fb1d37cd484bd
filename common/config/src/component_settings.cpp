#include "aftc/config/component_settings.hpp"

#include "aftc/config/yaml_fields.hpp"

namespace aftc {

namespace {
std::function<bool(int)> int_range(int lo, int hi) {
  return [lo, hi](int v) { return v >= lo && v <= hi; };
}
std::string range_text(int lo, int hi) { return "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"; }
}  // namespace

ComponentSettings load_component_settings(const std::string& path) {
  const YamlMap root(load_yaml_file(path), path, "");
  root.reject_unknown({"plant", "observer", "controller"});
  ComponentSettings s;

  const YamlMap plant = root.map("plant");
  plant.reject_unknown({"command_budget_fraction", "safe_state_periods", "max_lag_periods"});
  plant.read("command_budget_fraction", s.plant.command_budget_fraction, [](double v) { return v >= 0.05 && v <= 0.95; },
             "must be in [0.05, 0.95] (a part of the loop period)");
  plant.read("safe_state_periods", s.plant.safe_state_periods, int_range(1, 1000), range_text(1, 1000));
  plant.read("max_lag_periods", s.plant.max_lag_periods, int_range(1, 100000), range_text(1, 100000));

  const YamlMap observer = root.map("observer");
  observer.reject_unknown({"max_bridged_samples"});
  observer.read("max_bridged_samples", s.observer.max_bridged_samples, int_range(0, 1000), range_text(0, 1000));

  const YamlMap controller = root.map("controller");
  controller.reject_unknown({"estimate_stale_samples", "settle_samples"});
  controller.read("estimate_stale_samples", s.controller.estimate_stale_samples, int_range(1, 1000), range_text(1, 1000));
  controller.read("settle_samples", s.controller.settle_samples, int_range(0, 1000000), range_text(0, 1000000));
  return s;
}

}  // namespace aftc
