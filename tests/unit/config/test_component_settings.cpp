// Component settings (deploy/config/components.yaml): defaults, partial files, and bad values
// naming file, field and value.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <unistd.h>

#include "aftc/config/component_settings.hpp"
#include "../config_fixture.hpp"
#include "aftc/config/config_error.hpp"

using namespace aftc;

namespace {
using test::expect_load_error;
using test::write_temp;
void expect_settings_error(const std::string& yaml, const std::string& field, const std::string& value) {
  expect_load_error(load_component_settings, yaml, field, value);
}
}  // namespace

// Component settings (deploy/config/components.yaml).
TEST(ComponentSettings, DeployedFileStatesTheDefaults) {
  const ComponentSettings s = load_component_settings(std::string(AFTC_SOURCE_DIR) + "/deploy/config/components.yaml");
  const ComponentSettings d;
  EXPECT_EQ(s.plant.command_budget_fraction, d.plant.command_budget_fraction);
  EXPECT_EQ(s.plant.safe_state_periods, d.plant.safe_state_periods);
  EXPECT_EQ(s.plant.max_lag_periods, d.plant.max_lag_periods);
  EXPECT_EQ(s.observer.max_bridged_samples, d.observer.max_bridged_samples);
  EXPECT_EQ(s.controller.estimate_stale_samples, d.controller.estimate_stale_samples);
  EXPECT_EQ(s.controller.settle_samples, d.controller.settle_samples);
}

TEST(ComponentSettings, PartialFileKeepsDefaults) {
  const ComponentSettings s = load_component_settings(write_temp("partial_settings.yaml", "controller: {settle_samples: 50}\n"));
  EXPECT_EQ(s.controller.settle_samples, 50);
  EXPECT_EQ(s.controller.estimate_stale_samples, 4);
  EXPECT_EQ(s.plant.safe_state_periods, 5);
}

TEST(ComponentSettings, BadValuesNameFileFieldAndValue) {
  expect_settings_error("plant: {command_budget_fraction: 1.5}\n", "plant.command_budget_fraction", "1.5");
  expect_settings_error("plant: {safe_state_periods: 0}\n", "plant.safe_state_periods", "0");
  expect_settings_error("plant: {max_lag_periods: -3}\n", "plant.max_lag_periods", "-3");
  expect_settings_error("observer: {max_bridged_samples: 5000}\n", "observer.max_bridged_samples", "5000");
  expect_settings_error("controller: {estimate_stale_samples: many}\n", "controller.estimate_stale_samples", "many");
  expect_settings_error("controller: {settle_sample: 5}\n", "controller.settle_sample", "settle_sample");
  expect_settings_error("supervisor: {}\n", "supervisor", "supervisor");
}

TEST(ComponentSettings, EveryFieldIsReadAndTheRangeBoundsAreInclusive) {
  const ComponentSettings lo = load_component_settings(write_temp(
      "settings_lo.yaml",
      "plant: {command_budget_fraction: 0.05, safe_state_periods: 1, max_lag_periods: 1}\n"
      "observer: {max_bridged_samples: 0}\n"
      "controller: {estimate_stale_samples: 1, settle_samples: 0}\n"));
  EXPECT_EQ(lo.plant.command_budget_fraction, 0.05);
  EXPECT_EQ(lo.plant.safe_state_periods, 1);
  EXPECT_EQ(lo.plant.max_lag_periods, 1);
  EXPECT_EQ(lo.observer.max_bridged_samples, 0);
  EXPECT_EQ(lo.controller.estimate_stale_samples, 1);
  EXPECT_EQ(lo.controller.settle_samples, 0);
  const ComponentSettings hi = load_component_settings(write_temp(
      "settings_hi.yaml",
      "plant: {command_budget_fraction: 0.95, safe_state_periods: 1000, max_lag_periods: 100000}\n"
      "observer: {max_bridged_samples: 1000}\n"
      "controller: {estimate_stale_samples: 1000, settle_samples: 1000000}\n"));
  EXPECT_EQ(hi.plant.command_budget_fraction, 0.95);
  EXPECT_EQ(hi.plant.safe_state_periods, 1000);
  EXPECT_EQ(hi.plant.max_lag_periods, 100000);
  EXPECT_EQ(hi.observer.max_bridged_samples, 1000);
  EXPECT_EQ(hi.controller.estimate_stale_samples, 1000);
  EXPECT_EQ(hi.controller.settle_samples, 1000000);
  // An empty file is all defaults.
  const ComponentSettings empty = load_component_settings(write_temp("settings_empty.yaml", ""));
  EXPECT_EQ(empty.plant.max_lag_periods, 20);
  EXPECT_EQ(empty.observer.max_bridged_samples, 10);
}

TEST(ComponentSettings, JustOutsideTheRangesIsRefusedWithTheRange) {
  expect_settings_error("plant: {command_budget_fraction: 0.04}\n", "plant.command_budget_fraction",
                        "must be in [0.05, 0.95]");
  expect_settings_error("plant: {safe_state_periods: 1001}\n", "plant.safe_state_periods", "must be in [1, 1000]");
  expect_settings_error("plant: {max_lag_periods: 100001}\n", "plant.max_lag_periods", "must be in [1, 100000]");
  expect_settings_error("observer: {max_bridged_samples: -1}\n", "observer.max_bridged_samples", "must be in [0, 1000]");
  expect_settings_error("controller: {estimate_stale_samples: 0}\n", "controller.estimate_stale_samples",
                        "must be in [1, 1000]");
  expect_settings_error("controller: {settle_samples: 1000001}\n", "controller.settle_samples",
                        "must be in [0, 1000000]");
  // Integers only where a count is meant; sections must be mappings.
  expect_settings_error("plant: {safe_state_periods: 2.5}\n", "plant.safe_state_periods", "must be an integer");
  expect_settings_error("observer: [1]\n", "observer", "must be a mapping");
}
