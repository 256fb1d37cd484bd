// A run directory's files (aftc/sim/run_report.hpp): the CSV columns of a record, report.json's
// keys and values for small made-up cases, atomic writes and the readable tables.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "aftc/sim/run_report.hpp"
#include "csv_fields.hpp"

using namespace aftc;

namespace {

std::string temp(const std::string& name) { return testing::TempDir() + "/" + std::to_string(getpid()) + "_" + name; }

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

SimRecord sample_record() {
  SimRecord r;
  r.t = 0.5;
  r.road_f = 0.01;
  r.road_r = 0.02;
  r.y = {0.1, 0.2, 0.3, 0.4};
  for (int i = 0; i < 8; ++i) r.truth.x[i] = 1.0 + i;
  r.truth.zs_ddot = -1.5;
  r.truth.phi_ddot = 0.25;
  r.truth.defl_f = 0.03;
  r.truth.defl_r = -0.04;
  r.truth.tire_load_f = 120.0;
  r.truth.tire_load_r = -80.0;
  r.truth.force = {310.0, -20.0};
  r.u = {300.0, -25.0};
  r.uN = {250.0, -30.0};
  r.uC = {50.0, 5.0};
  r.f_true = {0.2, 0.1};
  r.f_hat = {0.19, 0.11};
  r.detected = true;
  r.compensation_on = false;
  r.isolation[0].kind = IsolatedKind::Loss;
  r.isolation[0].effectiveness = 0.45;
  r.isolation[1].kind = IsolatedKind::Stuck;
  r.isolation[1].stuck_force_n = 88.5;
  r.reconfigured = {0.0, 1.0};
  r.limited = {false, true};
  r.estimate_valid = false;
  r.estimate_age = 7;
  r.command_late = true;
  r.command_missing = false;
  r.stamp_ns = 123456789012345LL;
  r.preview = {12.5, -40.0};
  r.preview_weight = 0.25;
  r.preview_state = PreviewState::NotDelayed;
  r.road_height_front = 0.0125;
  r.speed_measured = 19.5;
  return r;
}

CaseResult made_up_case(const std::string& name, ControllerType type, bool fault, double scale) {
  CaseResult c;
  c.sim_case = {name, type, fault, CompensationMode::Auto};
  c.records.resize(3);
  int i = 1;
  for (const std::string& n : kIndicatorNames) {
    c.metrics.rms[n] = scale * i;
    c.metrics.peak[n] = 10 * scale * i;
    ++i;
  }
  c.metrics.comfort = {0.4 * scale, 1.2 * scale};
  c.metrics.fault_front = {5.7, 5.6, 0.3, 5.26, 0.9};
  c.metrics.fault_rear = {1.0, 1.1, 0.1, 10.0, 0.2};
  c.metrics.detection_delay_s = 0.012;
  c.metrics.compensation_on_fraction = 0.75;
  c.integrator_steps = 4321;
  return c;
}

}  // namespace

TEST(RunReport, CsvLineHasAValueUnderEveryHeaderColumn) {
  const std::vector<std::string> header = split_fields(csv_header());
  const std::vector<std::string> values = split_fields(csv_line(sample_record()));
  ASSERT_EQ(header.size(), 57u);
  ASSERT_EQ(values.size(), header.size());
  std::map<std::string, std::string> v;
  for (std::size_t i = 0; i < header.size(); ++i) v[header[i]] = values[i];
  EXPECT_EQ(v.size(), header.size());  // no duplicate column names
  EXPECT_EQ(v["t"], "0.5");
  EXPECT_EQ(v["road_r"], "0.02");
  EXPECT_EQ(v["y_defl_r"], "0.4");
  EXPECT_EQ(v["zs"], "1");
  EXPECT_EQ(v["zur_dot"], "8");
  EXPECT_EQ(v["zs_ddot"], "-1.5");
  EXPECT_EQ(v["tire_load_r"], "-80");
  EXPECT_EQ(v["force_f"], "310");
  EXPECT_EQ(v["u_r"], "-25");
  EXPECT_EQ(v["uN_f"], "250");
  EXPECT_EQ(v["uC_r"], "5");
  EXPECT_EQ(v["f_f"], "0.2");
  EXPECT_EQ(v["fhat_r"], "0.11");
  EXPECT_EQ(v["detected"], "1");
  EXPECT_EQ(v["compensation_on"], "0");
  EXPECT_EQ(v["estimate_valid"], "0");
  EXPECT_EQ(v["estimate_age"], "7");
  EXPECT_EQ(v["command_late"], "1");
  EXPECT_EQ(v["command_missing"], "0");
  EXPECT_EQ(v["stamp_ns"], "123456789012345");
  EXPECT_EQ(v["iso_f"], "2");  // loss
  EXPECT_EQ(v["iso_r"], "3");  // stuck
  EXPECT_EQ(v["eff_hat_f"], "0.45");
  EXPECT_EQ(v["eff_hat_r"], "1");
  EXPECT_EQ(v["stuck_hat_f"], "0");
  EXPECT_EQ(v["stuck_hat_r"], "88.5");
  EXPECT_EQ(v["reconf_r"], "1");
  EXPECT_EQ(v["limited_f"], "0");
  EXPECT_EQ(v["limited_r"], "1");
  EXPECT_EQ(v["preview_r"], "-40");
  EXPECT_EQ(v["preview_weight"], "0.25");
  EXPECT_EQ(v["preview_state"], "7");
  EXPECT_EQ(v["road_est_f"], "0.0125");
  EXPECT_EQ(v["speed_measured"], "19.5");
  // The shortest text that reads back to the same double.
  SimRecord r;
  r.truth.zs_ddot = 1.0 / 3.0;
  EXPECT_EQ(split_fields(csv_line(r))[15], "0.3333333333333333");
}

TEST(RunReport, CsvValuesReadBackBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  for (int n = 0; n < 2000; ++n) {
    SimRecord r;
    r.t = n * 1e-3;
    r.truth.x[3] = std::ldexp(mantissa(rng), exponent(rng));
    r.truth.tire_load_f = mantissa(rng) * 1e4;
    r.f_hat[1] = std::nextafter(mantissa(rng), 2.0);
    const std::vector<std::string> v = split_fields(csv_line(r));
    EXPECT_EQ(std::strtod(v[0].c_str(), nullptr), r.t);
    EXPECT_EQ(std::strtod(v[10].c_str(), nullptr), r.truth.x[3]);
    EXPECT_EQ(std::strtod(v[19].c_str(), nullptr), r.truth.tire_load_f);
    EXPECT_EQ(std::strtod(v[32].c_str(), nullptr), r.f_hat[1]);
  }
}

TEST(RunReport, ReportKeysAndValuesOfMadeUpCases) {
  Scenario s;
  s.name = "unit-report";
  s.description = "two made-up cases";
  s.time_mode = TimeMode::Continuous;
  s.rate_hz = 1000.0;
  s.record_rate_hz = 500.0;
  s.duration_s = 2.5;
  s.seed = 9;
  s.road.type = "random";
  s.road.speed_m_s = 20.0;
  s.road.rear_delayed = true;
  DesignResult d;
  d.gamma_opt = 1.5;
  d.gamma = 1.575;
  d.hinf_norm_verified = 1.55;
  d.passive_norm = 1.6;
  d.beta = 0.8;
  d.observer_norm_verified = 0.7;
  d.observer_method = ObserverMethod::Lmi;
  CaseResult ok = made_up_case("II_fault", ControllerType::II, true, 1.0);
  CaseResult failed = made_up_case("I_nofault", ControllerType::I, false, 2.0);
  failed.status = -3;
  CaseResult stopped = made_up_case("passive", ControllerType::Passive, false, 3.0);
  stopped.interrupted = true;
  const nlohmann::ordered_json j = make_report(s, d, {ok, failed, stopped}, 12.5);

  EXPECT_EQ(j.begin().key(), "scenario");
  EXPECT_EQ(j["scenario"], "unit-report");
  EXPECT_EQ(j["description"], "two made-up cases");
  EXPECT_EQ(j["time_mode"], "continuous");
  EXPECT_EQ(j["rate_hz"], 1000.0);
  EXPECT_EQ(j["record_rate_hz"], 500.0);
  EXPECT_EQ(j["duration_s"], 2.5);
  EXPECT_EQ(j["seed"], 9);
  EXPECT_EQ(j["road"]["type"], "random");
  EXPECT_EQ(j["road"]["speed_m_s"], 20.0);
  EXPECT_EQ(j["road"]["rear"], "delayed");
  EXPECT_EQ(j["plant_integrator"], "cvode");
  EXPECT_EQ(j["fault_unit_n"], 50.0);
  EXPECT_EQ(j["design"]["gamma"], 1.575);
  EXPECT_EQ(j["design"]["observer_norm_verified"], 0.7);
  EXPECT_EQ(j["design"]["observer_method"], "lmi");
  EXPECT_EQ(j["elapsed_s"], 12.5);
  EXPECT_FALSE(j.contains("paper_reference"));  // none in this scenario

  ASSERT_EQ(j["cases"].size(), 3u);
  const auto& c = j["cases"][0];
  EXPECT_EQ(c["name"], "II_fault");
  EXPECT_EQ(c["controller"], "II");
  EXPECT_EQ(c["fault"], true);
  EXPECT_EQ(c["compensation"], "auto");
  EXPECT_EQ(c["status"], "ok");
  EXPECT_EQ(c["samples"], 3);
  // The indicators in kIndicatorNames' order, with their values.
  std::vector<std::string> keys;
  for (auto it = c["rms"].begin(); it != c["rms"].end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, kIndicatorNames);
  EXPECT_EQ(c["rms"]["zs_ddot"], 1.0);
  EXPECT_EQ(c["rms"]["u_r"], 8.0);
  EXPECT_EQ(c["peak"]["defl_f"], 30.0);
  EXPECT_EQ(c["comfort"]["zs_ddot_wk_rms"], 0.4);
  EXPECT_EQ(c["comfort"]["zs_ddot_vdv"], 1.2);
  EXPECT_EQ(c["fault_estimation"]["front"]["rms_true"], 5.7);
  EXPECT_EQ(c["fault_estimation"]["front"]["error_percent_of_rms"], 5.26);
  EXPECT_EQ(c["fault_estimation"]["rear"]["max_abs_error"], 0.2);
  EXPECT_EQ(c["detection_delay_s"], 0.012);
  EXPECT_EQ(c["compensation_on_fraction"], 0.75);
  EXPECT_EQ(c["integrator_steps"], 4321);
  EXPECT_EQ(c["csv"], "II_fault.csv");
  EXPECT_EQ(j["cases"][1]["status"], "failed (-3)");
  EXPECT_EQ(j["cases"][1]["rms"]["zs_ddot"], 2.0);
  EXPECT_EQ(j["cases"][2]["status"], "interrupted");
  EXPECT_EQ(j["cases"][2]["controller"], "passive");

  s.paper_reference["I_fault.zs_ddot"] = 0.61;
  s.road.rear_delayed = false;
  const nlohmann::ordered_json with_ref = make_report(s, d, {}, 0.0);
  EXPECT_EQ(with_ref["paper_reference"]["I_fault.zs_ddot"], 0.61);
  EXPECT_EQ(with_ref["road"]["rear"], "identical");
  EXPECT_TRUE(with_ref["cases"].is_array());
  EXPECT_TRUE(with_ref["cases"].empty());
}

TEST(RunReport, CaseCsvIsWrittenWholeAndInPlace) {
  const std::string path = temp("case.csv");
  std::vector<SimRecord> records(4, sample_record());
  for (int i = 0; i < 4; ++i) records[i].t = 0.001 * i;
  write_case_csv(path, records);
  std::istringstream text(slurp(path));
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(text, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], csv_header());
  EXPECT_EQ(lines[3], csv_line(records[2]));
  EXPECT_EQ(split_fields(lines[4])[0], "0.003");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));  // renamed into place
  // Rewriting replaces the file.
  write_file_atomically(path, "replaced\n");
  EXPECT_EQ(slurp(path), "replaced\n");
  EXPECT_THROW(write_file_atomically(testing::TempDir() + "/no_such_dir/report.json", "{}"), std::runtime_error);
}

TEST(RunReport, TablesNameEveryCaseAndCompareWithThePaper) {
  Scenario s;
  s.name = "tables";
  CaseResult nofault = made_up_case("I_nofault", ControllerType::I, false, 1.0);
  CaseResult fault = made_up_case("I_fault", ControllerType::I, true, 1.1);
  fault.status = -3;
  CaseResult stopped = made_up_case("II_fault", ControllerType::II, true, 1.0);
  stopped.interrupted = true;
  std::ostringstream plain;
  print_tables(plain, s, {nofault, fault, stopped});
  const std::string out = plain.str();
  EXPECT_NE(out.find("Scenario tables (sampled, 1000 Hz, 10 s, road flat)"), std::string::npos) << out;
  EXPECT_NE(out.find("I_nofault"), std::string::npos);
  EXPECT_NE(out.find("(FAILED -3)"), std::string::npos) << out;
  EXPECT_NE(out.find("(INTERRUPTED after 3 samples)"), std::string::npos) << out;
  EXPECT_EQ(out.find("Comparison with the paper"), std::string::npos);  // no reference numbers
  // With the paper's numbers: ours | paper | relative difference (I_fault zs'' is 1.1 vs 1.0).
  s.paper_reference["I_fault.zs_ddot"] = 1.0;
  std::ostringstream compared;
  print_tables(compared, s, {nofault, fault, stopped});
  EXPECT_NE(compared.str().find("Comparison with the paper"), std::string::npos);
  EXPECT_NE(compared.str().find("1.1 | 1 | +10%"), std::string::npos) << compared.str();
}
