// Batch studies: seed lists, section sweep: (its refusals), the runs it expands to, and the
// statistics of the summary (mean, sd, 95 % interval with Student's t).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <unistd.h>

#include "aftc/config/config_error.hpp"
#include "aftc/sim/batch_summary.hpp"
#include "aftc/sim/sweep.hpp"

using namespace aftc;

namespace {
std::string write(const std::string& text) {
  const std::string path = testing::TempDir() + "/" + std::to_string(getpid()) + "_" +
                           testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml";
  std::ofstream(path) << text;
  return path;
}
const std::string kRandom = "road: {type: random, speed_kmh: 20}\n";
const std::string kBase =
    "duration_s: 1\n"
    "fault: {events: [{t: 0.1, actuator: both, kind: ramp, value: 100}, {t: 0.5, actuator: front, kind: loss, value: 0.5}]}\n";

void expect_refused(const std::string& sweep, const std::string& field, const std::string& words,
                    const std::string& road = kRandom) {
  const std::string path = write(kBase + road + "sweep: " + sweep + "\n");
  try {
    load_scenario(path);
    FAIL() << "accepted: " << sweep;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(Sweep, SeedLists) {
  EXPECT_EQ(parse_seed_list("1-4"), (std::vector<std::uint64_t>{1, 2, 3, 4}));
  EXPECT_EQ(parse_seed_list("7, 1-2,9"), (std::vector<std::uint64_t>{7, 1, 2, 9}));
  EXPECT_EQ(parse_seed_list("0"), (std::vector<std::uint64_t>{0}));
  for (const char* bad : {"", "5-1", "a", "1-", "-3", "1.5", "3000000000", "1-10000000", "1,,2"}) {
    EXPECT_THROW(parse_seed_list(bad), InvalidSetting) << bad;
  }
  try {
    parse_seed_list("5-1");
  } catch (const InvalidSetting& e) {
    EXPECT_NE(e.reason().find("empty"), std::string::npos) << e.what();
  }
}

TEST(Sweep, BadSectionsAreRefused) {
  expect_refused("{seeds: 5-1}", "sweep.seeds", "empty");
  expect_refused("{seeds: 1-4, speed: [10]}", "sweep.speed", "speed");
  expect_refused("{seeds: 1-10000000}", "sweep.seeds", "10000000");
  expect_refused("{seeds: 1-1000, speeds_kmh: [10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110]}", "sweep.seeds", "runs");
  expect_refused("{speeds_kmh: []}", "sweep.speeds_kmh", "non-empty");
  expect_refused("{speeds_kmh: [-3]}", "sweep.speeds_kmh", "-3");
  expect_refused("{road_classes: [C, Q]}", "sweep.road_classes", "Q");
  expect_refused("{road_classes: [C]}", "sweep.road_classes", "random road", "road: {type: bump, speed_kmh: 45}\n");
  expect_refused("{fault_scales: [x]}", "sweep.fault_scales", "x");
}

TEST(Sweep, ExpandsTheCrossProductGroupMajor) {
  const Scenario s = load_scenario(write(kBase + kRandom + "sweep: {seeds: 3-4, speeds_kmh: [20, 40], fault_scales: [0.5]}\n"));
  const std::vector<SweepRun> runs = expand_sweep(s, s.sweep);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].name, "speed-20kmh_fault-x0.5_seed-3");
  EXPECT_EQ(runs[1].name, "speed-20kmh_fault-x0.5_seed-4");
  EXPECT_EQ(runs[2].group, "speed-40kmh_fault-x0.5");
  EXPECT_EQ(runs[3].scenario.seed, 4u);
  EXPECT_EQ(runs[3].scenario.road.seed, 4u);
  EXPECT_NEAR(runs[3].scenario.road.speed_m_s, 40 / 3.6, 1e-12);
  EXPECT_DOUBLE_EQ(runs[0].scenario.faults[0].value, 0.5 * s.faults[0].value);  // the ramp's slope
  EXPECT_DOUBLE_EQ(runs[0].scenario.faults[1].value, 0.5);                      // loss: unchanged
  EXPECT_TRUE(runs[0].scenario.sweep.empty());
  const Scenario only_seeds = load_scenario(write(kBase + kRandom + "sweep: {seeds: [2, 8]}\n"));
  const auto r = expand_sweep(only_seeds, only_seeds.sweep);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[1].name, "seed-8");
  EXPECT_EQ(r[1].group, "all");
}

TEST(BatchSummary, StatisticsAndStudentT) {
  EXPECT_NEAR(student_t_975(1), 12.7062, 1e-4);
  EXPECT_NEAR(student_t_975(30), 2.04227, 1e-5);
  EXPECT_NEAR(student_t_975(40), 2.02108, 1e-4);
  EXPECT_NEAR(student_t_975(99), 1.98422, 1e-4);
  EXPECT_NEAR(student_t_975(1000000), 1.959964, 1e-5);
  const Statistics s = statistics({1, 2, 3, 4});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.sd, std::sqrt(5.0 / 3.0), 1e-15);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 4);
  EXPECT_NEAR(s.ci_high - s.mean, 3.18245 * std::sqrt(5.0 / 3.0) / 2, 1e-5);
  EXPECT_NEAR(s.mean - s.ci_low, s.ci_high - s.mean, 1e-15);
  const Statistics one = statistics({7});
  EXPECT_EQ(one.ci_low, 7);
  EXPECT_EQ(one.sd, 0);
}

TEST(BatchSummary, GroupsCasesAndLeavesOutFailedCases) {
  auto report = [](double zs, const char* status, double delay) {
    nlohmann::ordered_json c = {{"name", "II_fault"}, {"status", status}};
    c["rms"] = {{"zs_ddot", zs}};
    c["peak"] = {{"zs_ddot", 2 * zs}};
    c["comfort"] = {{"zs_ddot_wk_rms", zs / 2}};
    const nlohmann::ordered_json f = {{"rms_true", 1.0}};
    c["fault_estimation"] = {{"front", f}, {"rear", f}};
    c["compensation_on_fraction"] = 0.5;
    c["detection_delay_s"] = delay;
    return nlohmann::ordered_json{{"cases", nlohmann::ordered_json::array({c})}};
  };
  BatchSummary b;
  b.add_run("all", report(1.0, "ok", 0.01));
  b.add_run("all", report(3.0, "ok", -1));
  b.add_run("all", report(100.0, "failed (-4)", 0.02));
  const auto j = b.to_json();
  const auto& g = j["groups"][0];
  EXPECT_EQ(g["runs"], 3);
  EXPECT_EQ(g["failed_cases"], 1);
  EXPECT_EQ(g["cases"]["II_fault"]["rms.zs_ddot"]["n"], 2);
  EXPECT_DOUBLE_EQ(g["cases"]["II_fault"]["rms.zs_ddot"]["mean"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(g["cases"]["II_fault"]["peak.zs_ddot"]["max"].get<double>(), 6.0);
  EXPECT_EQ(g["cases"]["II_fault"]["detection_delay_s"]["n"], 1);  // only where detected
  std::ostringstream table;
  b.print_table(table);
  EXPECT_NE(table.str().find("rms.zs_ddot"), std::string::npos);
  EXPECT_NE(table.str().find("1 case(s) failed"), std::string::npos);
}
