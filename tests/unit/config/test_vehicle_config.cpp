// Vehicle/design YAML loading and validation (the controller method included): every bad input
// names file, field and value.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <unistd.h>

#include "../config_fixture.hpp"
#include "aftc/config/config_error.hpp"
#include "aftc/config/vehicle_config.hpp"

using namespace aftc;

namespace {
using test::expect_load_error;
using test::write_temp;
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

TEST(VehicleConfig, TheActuatorSection) {
  const VehicleConfig ideal = load_vehicle_config(std::string(AFTC_SOURCE_DIR) + "/deploy/config/vehicle.yaml");
  EXPECT_EQ(ideal.actuator, ActuatorParams{});  // the paper's ideal actuator with a 3000 N limit
  EXPECT_TRUE(ideal.actuator.ideal());
  EXPECT_EQ(ideal.actuator.force_limit_n, 3000.0);
  const VehicleConfig c = load_vehicle_config(write_temp(
      "actuator.yaml", "actuator:\n  time_constant_s: 0.0167\n  force_limit_n: 2500\n  rate_limit_n_per_s: 1.0e5\n"));
  EXPECT_EQ(c.actuator.time_constant_s, 0.0167);
  EXPECT_EQ(c.actuator.force_limit_n, 2500.0);
  EXPECT_EQ(c.actuator.rate_limit_n_per_s, 1e5);
  expect_error("actuator:\n  time_constant_s: -0.01\n", "actuator.time_constant_s", "-0.01");
  expect_error("actuator:\n  time_constant_s: 2\n", "actuator.time_constant_s", "2");
  expect_error("actuator:\n  force_limit_n: 0\n", "actuator.force_limit_n", "0");
  expect_error("actuator:\n  rate_limit_n_per_s: -1\n", "actuator.rate_limit_n_per_s", "-1");
  expect_error("actuator:\n  lag_s: 0.01\n", "actuator.lag_s", "");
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

TEST(VehicleConfig, MethodNamesRoundTripThroughTheFile) {
  for (ControllerMethod m : {ControllerMethod::PaperHinf, ControllerMethod::IsoH2, ControllerMethod::IsoHinf}) {
    const VehicleConfig c = load_vehicle_config(write_temp(std::string("method_") + to_string(m) + ".yaml",
                                                           std::string("design:\n  controller:\n    method: ") +
                                                               to_string(m) + "\n"));
    EXPECT_EQ(c.design.controller.method, m) << to_string(m);
  }
  EXPECT_STREQ(to_string(ControllerMethod::PaperHinf), "paper_hinf");
  EXPECT_STREQ(to_string(ControllerMethod::IsoH2), "iso_h2");
  EXPECT_STREQ(to_string(ControllerMethod::IsoHinf), "iso_hinf");
  expect_error("design:\n  controller:\n    method: ISO_H2\n", "design.controller.method", "ISO_H2");  // exact names
  for (ObserverMethod m : {ObserverMethod::Riccati, ObserverMethod::Lmi}) {
    const VehicleConfig c = load_vehicle_config(write_temp(std::string("observer_") + to_string(m) + ".yaml",
                                                           std::string("design:\n  observer:\n    method: ") +
                                                               to_string(m) + "\n"));
    EXPECT_EQ(c.design.observer.method, m) << to_string(m);
  }
}

TEST(VehicleConfig, ParametersCompareFieldByField) {
  const VehicleParams p;
  EXPECT_TRUE(p == VehicleParams{});
  EXPECT_FALSE(p != VehicleParams{});
  double VehicleParams::*fields[] = {&VehicleParams::ms, &VehicleParams::muf, &VehicleParams::mur, &VehicleParams::Iy,
                                     &VehicleParams::kf, &VehicleParams::kr,  &VehicleParams::ktf, &VehicleParams::ktr,
                                     &VehicleParams::cf, &VehicleParams::cr,  &VehicleParams::a,   &VehicleParams::b};
  for (double VehicleParams::*f : fields) {
    VehicleParams q;
    q.*f *= 1.0 + 1e-12;
    EXPECT_FALSE(p == q);
    EXPECT_TRUE(p != q);
  }
}

TEST(VehicleConfig, ValidateNamesTheSourceFieldAndValue) {
  auto expect_invalid = [](const VehicleConfig& c, const std::string& field, const std::string& value) {
    try {
      validate(c, "<in memory>");
      FAIL() << field;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), "<in memory>");
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_EQ(e.value(), value) << e.what();
    }
  };
  EXPECT_NO_THROW(validate(VehicleConfig{}, "<in memory>"));
  VehicleConfig c;
  c.vehicle.Iy = 0;
  expect_invalid(c, "vehicle.Iy", "0");
  c = VehicleConfig{};
  c.vehicle.cr = -2.5;
  expect_invalid(c, "vehicle.cr", "-2.5");
  c = VehicleConfig{};
  c.vehicle.cf = 0;  // no damper is allowed
  EXPECT_NO_THROW(validate(c, "<in memory>"));
  c = VehicleConfig{};
  c.design.controller.Sz[4] = 0;
  expect_invalid(c, "design.controller.Sz[4]", "0");
  c = VehicleConfig{};
  c.design.controller.bisection_rel_tol = 0.1;
  expect_invalid(c, "design.controller.bisection_rel_tol", "0.10000000000000001");  // 17 digits
  c = VehicleConfig{};
  c.design.controller.gamma_backoff = 10.0;  // the upper bound is included
  EXPECT_NO_THROW(validate(c, "<in memory>"));
  c.design.controller.gamma_backoff = 10.5;
  expect_invalid(c, "design.controller.gamma_backoff", "10.5");
  c = VehicleConfig{};
  c.design.controller.iso.tyre_load_ref_n[1] = -1;
  expect_invalid(c, "design.controller.iso.tyre_load_ref_n[1]", "-1");
  c = VehicleConfig{};
  c.design.controller.iso.pitch_arm_m = 0;  // pitch may be left out of the comfort cost
  EXPECT_NO_THROW(validate(c, "<in memory>"));
  c = VehicleConfig{};
  c.design.observer.lmi_gain_weight = 0;
  expect_invalid(c, "design.observer.lmi_gain_weight", "0");
  c = VehicleConfig{};
  c.design.observer.beta = std::nan("");
  expect_invalid(c, "design.observer.beta", "nan");
}

TEST(VehicleConfig, IsoSettingsAreReadFromTheFile) {
  const VehicleConfig c = load_vehicle_config(write_temp(
      "iso.yaml",
      "design:\n  controller:\n    method: iso_hinf\n    iso:\n      comfort_ref_m_s2: 0.5\n"
      "      deflection_ref_m: [0.02, 0.03]\n      variance_constraints: false\n"
      "      sensor_noise_density: [1e-3, 1e-4, 1e-5, 1e-6]\n"));
  EXPECT_EQ(c.design.controller.method, ControllerMethod::IsoHinf);
  EXPECT_EQ(c.design.controller.iso.comfort_ref_m_s2, 0.5);
  EXPECT_EQ(c.design.controller.iso.deflection_ref_m[0], 0.02);
  EXPECT_EQ(c.design.controller.iso.deflection_ref_m[1], 0.03);
  EXPECT_FALSE(c.design.controller.iso.variance_constraints);
  EXPECT_EQ(c.design.controller.iso.sensor_noise_density[3], 1e-6);
  EXPECT_EQ(c.design.controller.iso.force_ref_n, IsoDesignConfig{}.force_ref_n);  // default kept
  expect_error("design:\n  controller:\n    iso:\n      deflection_ref_m: [0.02, -0.03]\n",
               "design.controller.iso.deflection_ref_m[1]", "-0.03");
  expect_error("design:\n  controller:\n    iso:\n      variance_constraints: sometimes\n",
               "design.controller.iso.variance_constraints", "sometimes");
  expect_error("design:\n  observer:\n    lmi_gain_weight: -1\n", "design.observer.lmi_gain_weight", "-1");
}
