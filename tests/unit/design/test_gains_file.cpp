// Gains files: exact round trip (YAML and JSON) of the paper's and the comfort design, refusal
// of mismatched, damaged or tampered files.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <unistd.h>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "aftc/config/config_error.hpp"
#include "aftc/design/gains_file.hpp"
#include "../design_fixture.hpp"

using namespace aftc;
using aftc::test::comfort_design;
using aftc::test::paper_design;

namespace {
// Unique per process: ctest runs the tests of this file in parallel processes.
std::string temp(const std::string& name) { return testing::TempDir() + "/" + std::to_string(getpid()) + "_" + name; }
std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST(GainsFile, RoundTripIsExact) {
  for (const std::string name : {"gains.yaml", "gains.json"}) {
    const std::string path = temp(name);
    write_gains_file(paper_design(), path);
    const DesignResult r = load_gains_for(path, VehicleConfig{});
    EXPECT_EQ(r.K.Ac, paper_design().K.Ac) << name;
    EXPECT_EQ(r.K.Bc, paper_design().K.Bc) << name;
    EXPECT_EQ(r.K.Cc, paper_design().K.Cc) << name;
    EXPECT_EQ(r.K.Dc, paper_design().K.Dc) << name;
    EXPECT_EQ(r.L, paper_design().L) << name;
    EXPECT_EQ(r.M, paper_design().M) << name;
    EXPECT_EQ(r.gamma, paper_design().gamma) << name;
    EXPECT_NEAR(r.hinf_norm_verified, paper_design().hinf_norm_verified, 1e-9);
  }
}

TEST(GainsFile, RefusesOtherVehicle) {
  const std::string path = temp("gains_vehicle.yaml");
  write_gains_file(paper_design(), path);
  VehicleConfig heavier;
  heavier.vehicle.ms = 720.0;
  try {
    load_gains_for(path, heavier);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "vehicle.ms");
    EXPECT_NE(std::string(e.what()).find("720"), std::string::npos) << e.what();
  }
  VehicleConfig other_m;
  other_m.design.fault_gain_n = 100.0;
  EXPECT_THROW(load_gains_for(path, other_m), ConfigError);
}

TEST(GainsFile, KeepsTheActuatorAndRefusesAnother) {
  DesignResult limited = paper_design();
  limited.config.actuator.rate_limit_n_per_s = 2e5;  // not part of the linear design
  const std::string path = temp("gains_actuator.yaml");
  write_gains_file(limited, path);
  VehicleConfig expected;
  expected.actuator = limited.config.actuator;
  const DesignResult r = load_gains_for(path, expected);
  EXPECT_EQ(r.config.actuator, limited.config.actuator);
  EXPECT_EQ(r.K_conditioning, paper_design().K_conditioning);  // made again from Controller I
  try {
    load_gains_for(path, VehicleConfig{});  // no rate limit
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "actuator.rate_limit_n_per_s");
  }
}

TEST(GainsFile, DesignBehindALagRoundTripsAndIsRefusedForAnother) {
  const DesignResult& lagged = test::lagged_paper_design();
  const std::string path = temp("gains_lagged.yaml");
  write_gains_file(lagged, path);
  VehicleConfig expected;
  expected.actuator = lagged.config.actuator;
  const DesignResult r = load_gains_for(path, expected);
  EXPECT_EQ(r.K.Ac, lagged.K.Ac);
  EXPECT_EQ(r.single_actuator[1].Ac.rows(), kStates + 6);
  EXPECT_EQ(r.single_actuator[1].Ac, lagged.single_actuator[1].Ac);
  try {
    load_gains_for(path, VehicleConfig{});  // the ideal actuator
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "actuator.time_constant_s");
  }
  // A lagged design's file that claims the ideal actuator: its single-actuator controllers have
  // the wrong order, and Controller I fails verification on the ideal plant.
  std::string text = slurp(path);
  const std::string key = "time_constant_s: ";
  const auto at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.replace(at + key.size(), text.find('\n', at) - at - key.size(), "0");
  const std::string forged = temp("gains_lagged_forged.yaml");
  std::ofstream(forged) << text;
  EXPECT_THROW(load_gains_for(forged, VehicleConfig{}), ConfigError);
}

TEST(GainsFile, RefusesWrongDimensionsAndBadNumbers) {
  const std::string good = gains_to_string(paper_design(), "yaml");
  const std::string path = temp("gains_bad.yaml");
  // Drop the last row of L: 9 rows instead of 10.
  {
    std::string text = good;
    const auto lpos = text.find("\n  L:");
    ASSERT_NE(lpos, std::string::npos);
    const auto mpos = text.find("\n  M:", lpos);
    const auto last_row = text.rfind("\n    - ", mpos);
    text.erase(last_row, mpos - last_row);
    std::ofstream(path) << text;
    try {
      read_gains_file(path);
      FAIL();
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), "observer.L") << e.what();
    }
  }
  // A non-number inside Ac.
  {
    std::string text = good;
    const auto pos = text.find("Ac:");
    const auto bracket = text.find('[', pos);
    text.replace(bracket + 1, 1, "x");
    std::ofstream(path) << text;
    EXPECT_THROW(read_gains_file(path), ConfigError);
  }
  // Wrong format tag.
  {
    std::string text = std::regex_replace(good, std::regex("aftc-gains"), "something-else");
    std::ofstream(path) << text;
    try {
      read_gains_file(path);
      FAIL();
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), "format");
    }
  }
}

TEST(GainsFile, TamperedGainsFailVerification) {
  DesignResult tampered = paper_design();
  tampered.K.Bc *= 40.0;
  const std::string path = temp("gains_tampered.json");
  write_gains_file(tampered, path);
  EXPECT_NO_THROW(read_gains_file(path));  // well-formed
  EXPECT_THROW(load_gains_for(path, VehicleConfig{}), ConfigError);
  EXPECT_NE(slurp(path).find("\"Ac\""), std::string::npos);
}

TEST(ComfortDesign, GainsFileRoundTripAndReverification) {
  const DesignResult& d = comfort_design();
  for (const std::string name : {"comfort.yaml", "comfort.json"}) {
    const std::string path = temp(name);
    write_gains_file(d, path);
    const DesignResult r = load_gains_for(path, VehicleConfig{});  // any config with this vehicle
    EXPECT_EQ(r.config.design.controller.method, ControllerMethod::IsoH2);
    EXPECT_EQ(r.K.Ac, d.K.Ac);
    EXPECT_EQ(r.K.Bc, d.K.Bc);
    EXPECT_EQ(r.K.Cc, d.K.Cc);
    EXPECT_EQ(r.L, d.L);
    EXPECT_EQ(r.config.design.controller.iso.tyre_load_ref_n, d.config.design.controller.iso.tyre_load_ref_n);
    EXPECT_NEAR(r.h2_cost, d.h2_cost, 1e-9 * d.h2_cost);
  }
  // Gains that are not H2-optimal for their stored configuration are refused.
  DesignResult tampered = d;
  tampered.K.Cc *= 1.01;
  const std::string path = temp("comfort_tampered.yaml");
  write_gains_file(tampered, path);
  EXPECT_THROW(load_gains_for(path, VehicleConfig{}), ConfigError);
  DesignResult other_weights = d;
  other_weights.config.design.controller.iso.force_ref_n = 300.0;
  const std::string path2 = temp("comfort_other_weights.yaml");
  write_gains_file(other_weights, path2);
  EXPECT_THROW(load_gains_for(path2, VehicleConfig{}), ConfigError);
}

TEST(GainsFile, JsonStatesFormatVersionAndShapes) {
  const std::string text = gains_to_string(paper_design(), "json");
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["format"], "aftc-gains");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["vehicle"]["ms"], 600.0);
  EXPECT_EQ(j["design"]["fault_gain_n"], 50.0);
  EXPECT_EQ(j["design"]["controller"]["method"], "paper_hinf");
  EXPECT_EQ(j["design"]["observer"]["method"], "riccati");
  EXPECT_EQ(j["controller"]["order"], 12);
  EXPECT_EQ(j["controller"]["Ac"].size(), 12u);
  EXPECT_EQ(j["controller"]["Bc"][0].size(), 4u);
  EXPECT_EQ(j["controller"]["Cc"].size(), 2u);
  EXPECT_EQ(j["observer"]["L"].size(), 10u);
  EXPECT_EQ(j["observer"]["L"][9].size(), 4u);
  EXPECT_EQ(j["observer"]["M"][0][0], 50.0);
  EXPECT_EQ(j["controller"]["Ac"][3][7].get<double>(), paper_design().K.Ac(3, 7));  // rows of the matrix
  EXPECT_EQ(j["verified"]["gamma"].get<double>(), paper_design().gamma);
  EXPECT_EQ(j["verified"]["closed_loop_stable"], true);
  EXPECT_THROW(gains_to_string(paper_design(), "xml"), std::invalid_argument);
  // YAML and JSON carry the same numbers.
  const std::string y = temp("same.yaml"), js = temp("same.json");
  write_gains_file(paper_design(), y);
  write_gains_file(paper_design(), js);
  EXPECT_EQ(slurp(js), text);  // the .json extension selects JSON
  const DesignResult a = read_gains_file(y), b = read_gains_file(js);
  EXPECT_EQ(a.K.Ac, b.K.Ac);
  EXPECT_EQ(a.L, b.L);
  EXPECT_EQ(a.config.vehicle, b.config.vehicle);
}

TEST(GainsFile, DamagedFilesNameTheField) {
  const std::string good = gains_to_string(paper_design(), "json");
  const std::string path = temp("gains_damaged.json");
  auto expect_field = [&](const std::string& text, const std::string& field) {
    std::ofstream(path) << text;
    try {
      read_gains_file(path);
      FAIL() << field;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_EQ(e.file(), path);
    }
  };
  auto edit = [&](const std::function<void(nlohmann::ordered_json&)>& change) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(good);
    change(j);
    return j.dump(2);
  };
  expect_field(edit([](auto& j) { j["version"] = 2; }), "version");
  expect_field(edit([](auto& j) { j["vehicle"].erase("ms"); }), "vehicle.ms");
  expect_field(edit([](auto& j) { j["vehicle"]["ms"] = -600.0; }), "vehicle.ms");
  expect_field(edit([](auto& j) { j["controller"]["order"] = -1; }), "controller.order");
  expect_field(edit([](auto& j) { j["controller"]["order"] = 11; }), "controller.Ac");  // 12 rows
  expect_field(edit([](auto& j) { j["controller"].erase("Dc"); }), "controller.Dc");
  expect_field(edit([](auto& j) { j["controller"]["Cc"][1].erase(0); }), "controller.Cc[1]");
  expect_field(edit([](auto& j) { j["controller"]["Bc"][2][3] = "x"; }), "controller.Bc[2][3]");
  // found by fuzz_gains: a controller that admits no anti-windup conditioning gain
  expect_field(edit([](auto& j) { j["controller"]["Ac"][2][7] = -1.2406155954135578e305; }), "controller.Ac");
  expect_field(edit([](auto& j) { j["observer"]["M"][0][0] = 49.0; }), "observer.M");
  expect_field(edit([](auto& j) { j["design"]["observer"]["method"] = "kalman"; }), "design.observer.method");
  expect_field("[1, 2]", "<root>");
  EXPECT_THROW(read_gains_file(testing::TempDir() + "/no_such_gains.yaml"), ConfigError);
  // Writing where no file can be made: a ConfigError for the path, nothing left behind.
  const std::string nowhere = testing::TempDir() + "/no_such_dir/gains.yaml";
  try {
    write_gains_file(paper_design(), nowhere);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "<file>");
    EXPECT_EQ(e.file(), nowhere);
  }
}

TEST(GainsFile, TheAntiWindupGainIsStoredAndChecked) {
  const std::string path = temp("gains_lc.yaml");
  write_gains_file(paper_design(), path);
  const std::string good = slurp(path);
  ASSERT_NE(good.find("\n  Lc:"), std::string::npos);
  EXPECT_EQ(load_gains_for(path, VehicleConfig{}).K_conditioning, paper_design().K_conditioning);
  // A file without it gets one designed on reading: the same gain.
  {
    std::string text = good;
    const auto at = text.find("\n  Lc:");
    const auto end = text.find("\n  ", at + 6);
    const auto next_key = text.find_first_not_of(' ', end + 1);
    ASSERT_NE(next_key, std::string::npos);
    // Drop the Lc block: its rows are indented deeper than the controller's keys.
    std::size_t stop = at + 1;
    while (true) {
      stop = text.find('\n', stop);
      if (stop == std::string::npos || text.compare(stop + 1, 4, "    ") != 0) break;
      ++stop;
    }
    text.erase(at, stop - at);
    ASSERT_EQ(text.find("\n  Lc:"), std::string::npos);
    const std::string without = temp("gains_without_lc.yaml");
    std::ofstream(without) << text;
    EXPECT_EQ(load_gains_for(without, VehicleConfig{}).K_conditioning, paper_design().K_conditioning);
  }
  // A gain that leaves Ac - Lc Cc unstable is refused, naming the field.
  DesignResult bad = paper_design();
  bad.K_conditioning = -100.0 * bad.K.Cc.transpose();
  const std::string tampered = temp("gains_bad_lc.yaml");
  write_gains_file(bad, tampered);
  try {
    load_gains_for(tampered, VehicleConfig{});
    FAIL() << "an unstable conditioning gain was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "controller.Lc") << e.what();
  }
}
