// Vehicle/design YAML loading and validation (the controller method included): every bad input
// names file, field and value.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <unistd.h>

#include "aftc/config/config_error.hpp"
#include "aftc/config/vehicle_config.hpp"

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
void expect_error(const std::string& yaml, const std::string& field, const std::string& value) {
  expect_load_error(load_vehicle_config, yaml, field, value);
}
std::string temp(const std::string& name) { return testing::TempDir() + "/" + std::to_string(getpid()) + "_" + name; }
}  // namespace

TEST(VehicleConfig, DeployedFileEqualsPaperTable1) {
  const VehicleConfig c = load_vehicle_config(std::string(AFTC_SOURCE_DIR) + "/deploy/config/vehicle.yaml");
  EXPECT_EQ(c.vehicle, VehicleParams{});
  EXPECT_EQ(c.design.fault_gain_n, 50.0);
  EXPECT_EQ(c.design.controller.eps_reg, 1e-3);
  EXPECT_EQ(c.design.controller.gamma_backoff, 1.05);
  EXPECT_EQ(c.design.observer.method, ObserverMethod::Riccati);
  EXPECT_EQ(c.design.observer.eps_obs, 2e-4);
  EXPECT_EQ(c.design.observer.beta, 0.8);
}

TEST(VehicleConfig, PartialFileKeepsDefaults) {
  const VehicleConfig c = load_vehicle_config(write_temp("partial.yaml", "vehicle:\n  ms: 720\n"));
  EXPECT_EQ(c.vehicle.ms, 720.0);
  EXPECT_EQ(c.vehicle.Iy, 3000.0);
  const VehicleConfig l = load_vehicle_config(write_temp("lmi.yaml", "design:\n  observer:\n    method: lmi\n"));
  EXPECT_EQ(l.design.observer.method, ObserverMethod::Lmi);
}

TEST(VehicleConfig, BadValuesNameFileFieldAndValue) {
  expect_error("vehicle:\n  ms: -600\n", "vehicle.ms", "-600");
  expect_error("vehicle:\n  ktf: 0\n", "vehicle.ktf", "0");
  expect_error("vehicle:\n  cf: -1\n", "vehicle.cf", "-1");
  expect_error("vehicle:\n  kf: stiff\n", "vehicle.kf", "stiff");
  expect_error("vehicle:\n  a: .nan\n", "vehicle.a", ".nan");
  expect_error("vehicle:\n  mass: 600\n", "vehicle.mass", "");
  expect_error("design:\n  controller:\n    gamma_backoff: 0.9\n", "design.controller.gamma_backoff", "0.9");
  expect_error("design:\n  controller:\n    eps_reg: 0\n", "design.controller.eps_reg", "0");
  expect_error("design:\n  controller:\n    Sz: [1, 2, 3]\n", "design.controller.Sz", "[1, 2, 3]");
  expect_error("design:\n  controller:\n    Sw: [1, 2, -3, 4]\n", "design.controller.Sw[2]", "-3");
  expect_error("design:\n  observer:\n    method: kalman\n", "design.observer.method", "kalman");
  expect_error("design:\n  observer:\n    eps_obs: 0\n", "design.observer.eps_obs", "0");
  expect_error("design:\n  fault_gain_n: -50\n", "design.fault_gain_n", "-50");
  expect_error("vehicles:\n  ms: 1\n", "vehicles", "");
  expect_error("vehicle: [1, 2]\n", "vehicle", "[1, 2]");
}

TEST(VehicleConfig, MalformedOrMissingFile) {
  expect_error("vehicle:\n  ms: [600\n", "<file>", "");
  EXPECT_THROW(load_vehicle_config("/nonexistent/vehicle.yaml"), ConfigError);
}

TEST(ComfortDesign, ConfigSelectsTheMethod) {
  const VehicleConfig shipped = load_vehicle_config(std::string(AFTC_SOURCE_DIR) + "/deploy/config/vehicle-comfort.yaml");
  EXPECT_EQ(shipped.design.controller.method, ControllerMethod::IsoH2);
  EXPECT_EQ(shipped.vehicle, VehicleParams{});
  const VehicleConfig paper = load_vehicle_config(std::string(AFTC_SOURCE_DIR) + "/deploy/config/vehicle.yaml");
  EXPECT_EQ(paper.design.controller.method, ControllerMethod::PaperHinf);  // the paper's studies stay the paper's
  const std::string bad = temp("bad_method.yaml");
  std::ofstream(bad) << "design:\n  controller:\n    method: lqr\n";
  try {
    load_vehicle_config(bad);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "design.controller.method");
    EXPECT_NE(std::string(e.what()).find("lqr"), std::string::npos);
  }
  const std::string typo = temp("bad_iso.yaml");
  std::ofstream(typo) << "design:\n  controller:\n    iso:\n      comfort_ref: 1\n";
  EXPECT_THROW(load_vehicle_config(typo), ConfigError);
  const std::string negative = temp("bad_iso_value.yaml");
  std::ofstream(negative) << "design:\n  controller:\n    iso:\n      max_tyre_load_vs_passive: -1\n";
  EXPECT_THROW(load_vehicle_config(negative), ConfigError);
}
