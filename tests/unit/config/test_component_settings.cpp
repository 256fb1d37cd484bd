// Component settings (deploy/config/components.yaml): defaults, partial files, and bad values
// naming file, field and value.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <unistd.h>

#include "aftc/config/component_settings.hpp"
#include "aftc/config/config_error.hpp"

using namespace aftc;

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  // Tests run in parallel processes (ctest -j): every file name is unique to its test.
  const std::string path = testing::TempDir() + "/" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

/// Expects `load` (a config loader) to throw a ConfigError whose message names the file, the
/// field and the value.
template <class Load>
void expect_load_error(Load load, const std::string& yaml, const std::string& field, const std::string& value) {
  const std::string path = write_temp(std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" + "bad_config.yaml", yaml);
  try {
    load(path);
    FAIL() << "no error for: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(value), std::string::npos) << e.what();
  }
}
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
  EXPECT_EQ(s.controller.estimate_stale_samples, 5);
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
