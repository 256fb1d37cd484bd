// Scenario files: the shipped ones load; bad ones name file, field and value.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "aftc/config/config_error.hpp"
#include "aftc/sim/scenario.hpp"

using namespace aftc;

namespace {
std::string write(const std::string& name, const std::string& text) {
  // Tests run in parallel processes (ctest -j): every file name is unique to its process.
  const std::string path = testing::TempDir() + "/" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}
void expect_error(const std::string& yaml, const std::string& field, const std::string& value) {
  const std::string path = write(std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" + "bad_scenario.yaml", yaml);
  try {
    load_scenario(path);
    FAIL() << "accepted: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(value), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}
const std::string kRoad = "road: {type: bump, speed_kmh: 45}\n";
}  // namespace

TEST(Scenario, ShippedScenariosLoad) {
  const std::string dir = std::string(AFTC_SOURCE_DIR) + "/deploy/scenarios";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_scenario(entry.path().string())) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 6);
  const Scenario bump = load_scenario(dir + "/paper-bump.yaml");
  EXPECT_EQ(bump.cases.size(), 6u);
  EXPECT_NEAR(bump.road.speed_m_s, 12.5, 1e-12);
  EXPECT_EQ(bump.faults.size(), 3u);
}

TEST(Scenario, ThePlantTakesTheVehiclesActuatorUnlessItsSectionSetsOne) {
  const std::string vehicle = write("lagged_vehicle.yaml",
                                    "actuator: {time_constant_s: 0.02, force_limit_n: 2000, rate_limit_n_per_s: 50000}\n");
  const Scenario s = load_scenario(write("lagged.yaml", "vehicle: " + vehicle + "\n" + kRoad));
  EXPECT_TRUE(s.plant.actuator_lag);
  EXPECT_EQ(s.plant.actuator_time_constant_s, 0.02);
  EXPECT_EQ(s.plant.force_limit_n, 2000.0);
  EXPECT_EQ(s.plant.actuator_rate_limit_n_per_s, 50000.0);
  EXPECT_FALSE(s.plant.saturation);  // saturation stays the scenario's choice
  // A mismatch study: the scenario's plant section overrides the vehicle's actuator.
  const Scenario m = load_scenario(write("mismatch.yaml", "vehicle: " + vehicle + "\n" + kRoad +
                                                              "plant: {actuator_lag: false}\n"));
  EXPECT_FALSE(m.plant.actuator_lag);
  EXPECT_EQ(m.plant.actuator_rate_limit_n_per_s, 0.0);
  const Scenario ideal = load_scenario(write("ideal.yaml", kRoad));
  EXPECT_FALSE(ideal.plant.actuator_lag);
  expect_error(kRoad + "plant: {actuator_rate_limit_n_per_s: 1000}\n", "plant.actuator_rate_limit_n_per_s", "1000");
}

TEST(Scenario, PaperUnitsAreConvertedToNewtons) {
  const Scenario s = load_scenario(write("units.yaml", kRoad + "fault:\n  unit: paper\n  events:\n    - {t: 1, kind: ramp, value: 2}\n"));
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_DOUBLE_EQ(s.faults[0].value, 100.0);  // 2 units/s x 50 N
  EXPECT_EQ(s.faults[0].actuator, Actuator::Both);
}

TEST(Scenario, RecordRateDefaultsToTheLoopRate) {
  EXPECT_DOUBLE_EQ(load_scenario(write("rate300.yaml", kRoad + "rate_hz: 300\n")).record_rate_hz, 300.0);
  EXPECT_DOUBLE_EQ(load_scenario(write("rate500.yaml", kRoad + "rate_hz: 500\nrecord_rate_hz: 1000\n")).record_rate_hz, 1000.0);
  EXPECT_DOUBLE_EQ(load_scenario(write("rate_default.yaml", kRoad)).record_rate_hz, 1000.0);
}

TEST(Scenario, BadFilesNameFileFieldAndValue) {
  expect_error("road: {type: cobblestone, speed_kmh: 45}\n", "road.type", "cobblestone");
  expect_error(kRoad + "duration_s: -10\n", "duration_s", "-10");
  expect_error(kRoad + "fault:\n  events:\n    - {t: 1, actuator: middle, kind: ramp, value: 1}\n",
               "fault.events[0].actuator", "middle");
  expect_error(kRoad + "fault:\n  events:\n    - {t: 1, kind: melt}\n", "fault.events[0].kind", "melt");
  expect_error(kRoad + "fault:\n  events:\n    - {t: 1, kind: loss, value: 1.5}\n", "fault.events[0].value", "1.5");
  expect_error(kRoad + "fault:\n  events:\n    - {t: 20, kind: clear}\n", "fault.events[0].t", "20");
  expect_error(kRoad + "rate_hz: 300\nrecord_rate_hz: 1000\n", "rate_hz", "300");
  expect_error(kRoad + "time_mode: warp\n", "time_mode", "warp");
  expect_error(kRoad + "cases:\n  - {controller: III}\n", "cases[0].controller", "III");
  expect_error(kRoad + "cases:\n  - {controller: I}\n  - {controller: I}\n", "cases[1].name", "I_nofault");
  expect_error(kRoad + "diagnosis: {on_threshold: 0.1, off_threshold: 0.2}\n", "diagnosis.off_threshold",
               "'diagnosis.off_threshold' = 0.2: must be >= 0 and below on_threshold (on_threshold = 0.1)");
  // The default off_threshold (0.1) against a lower on_threshold: the value in effect is named.
  expect_error(kRoad + "diagnosis: {on_threshold: 0.05}\n", "diagnosis.off_threshold",
               "'diagnosis.off_threshold' = 0.1 (default): must be >= 0 and below on_threshold (on_threshold = 0.05)");
  expect_error(kRoad + "diagnosis: {confirm_samples: 200000}\n", "diagnosis.confirm_samples",
               "'diagnosis.confirm_samples' = 200000: must be in 1..100000");
  expect_error(kRoad + "plant: {rtol: 2}\n", "plant.rtol", "2");
  expect_error(kRoad + "speed: 3\n", "speed", "");
  expect_error("road: {type: random}\n", "road.speed_kmh", "");
  expect_error("duration_s: 10\n", "road", "");
  expect_error(kRoad + "vehicle: nowhere.yaml\n", "vehicle", "nowhere.yaml");
  expect_error("road: {type: bump, speed_kmh: 45\n", "<file>", "");
  expect_error("road: {type: csv, speed_kmh: 45, csv: missing.csv}\n", "road.csv_path", "missing.csv");
  expect_error("road: {type: random, speed_kmh: 45, white_noise: pink}\n", "road.white_noise", "pink");
}

TEST(Scenario, FuzzFoundInputsGiveConfigErrors) {
  // Inputs the fuzzer found crashing (kept in tests/fuzz/regressions/scenario): each must now be
  // a clean ConfigError, never another exception.
  const std::string dir = std::string(AFTC_SOURCE_DIR) + "/tests/fuzz/regressions/scenario";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++n;
    try {
      load_scenario(entry.path().string());
    } catch (const ConfigError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << entry.path() << ": " << e.what();
    }
  }
  EXPECT_GE(n, 1);
}

TEST(Scenario, IsolationSectionIsReadAndValidated) {
  const Scenario d = load_scenario(write("iso_default.yaml", kRoad));
  EXPECT_TRUE(d.isolation.enabled);
  EXPECT_EQ(d.isolation.loss_response, LossResponse::Compensate);
  const Scenario s = load_scenario(write("iso.yaml", kRoad +
                                                        "isolation: {window_s: 0.3, recover_confirm_s: 0.08, "
                                                        "loss_response: rescale, enabled: false}\n"
                                                        "cases:\n  - {controller: II, fault: true, reconfigure: false}\n"));
  EXPECT_DOUBLE_EQ(s.isolation.window_s, 0.3);
  EXPECT_DOUBLE_EQ(s.isolation.recover_confirm_s, 0.08);
  EXPECT_EQ(s.isolation.loss_response, LossResponse::Rescale);
  EXPECT_FALSE(s.isolation.enabled);
  EXPECT_FALSE(s.cases.at(0).reconfigure);
  expect_error(kRoad + "isolation: {stuck_ratio: 2}\n", "isolation.stuck_ratio", "2");
  expect_error(kRoad + "isolation: {recover_confirm_s: -1}\n", "isolation.recover_confirm_s", "-1");
  expect_error(kRoad + "isolation: {loss_response: scale}\n", "isolation.loss_response", "scale");
  expect_error(kRoad + "isolation: {windows_s: 1}\n", "isolation.windows_s", "windows_s");
}
