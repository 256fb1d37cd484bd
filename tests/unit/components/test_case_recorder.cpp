// The supervisor's recorder of a case (streamed, bounded memory) and its duration histogram.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "aftc/sim/run_report.hpp"
#include "supervisor/case_recorder.hpp"

namespace aftc::supervisor {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DurationHistogram, ExactBelow256NsAndWithinA256thAbove) {
  DurationHistogram small;
  for (long long ns : {5, 1999, 200, 200, 12}) small.add(ns);
  StageSummary s = small.summary();
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.p50, 0.2);   // sorted 5 12 200 200 1999: rank 2
  EXPECT_DOUBLE_EQ(s.max, 1.999);
  EXPECT_DOUBLE_EQ(s.mean, (5 + 1999 + 200 + 200 + 12) / 5.0 * 1e-3);

  // Seeded log-uniform durations from 1 us to 10 s: each percentile within 1/256 of the exact one.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> exponent(3.0, 10.0);
  DurationHistogram h;
  std::vector<long long> v;
  for (int i = 0; i < 20000; ++i) {
    const long long ns = static_cast<long long>(std::pow(10.0, exponent(rng)));
    v.push_back(ns);
    h.add(ns);
  }
  std::sort(v.begin(), v.end());
  s = h.summary();
  auto exact = [&](double q) { return v[static_cast<std::size_t>(q * (v.size() - 1) + 0.5)] * 1e-3; };
  for (auto [got, q] : {std::pair{s.p50, 0.5}, {s.p99, 0.99}, {s.p999, 0.999}}) {
    EXPECT_NEAR(got, exact(q), exact(q) / 256) << q;
  }
  EXPECT_DOUBLE_EQ(s.max, v.back() * 1e-3);

  // Negative durations (clocks of two hosts) stay negative and in order.
  DurationHistogram neg;
  for (long long ns : {-5000000, 4000, -3000}) neg.add(ns);
  s = neg.summary();
  EXPECT_NEAR(s.p50, -3.0, 3.0 / 256);  // sorted -5000000 -3000 4000: rank 1
  EXPECT_NEAR(s.p999, 4.0, 4.0 / 256);
  DurationHistogram extremes;  // the whole range of a long long has a bucket
  for (long long ns : {std::numeric_limits<long long>::min(), 0LL, std::numeric_limits<long long>::max()}) extremes.add(ns);
  EXPECT_NEAR(extremes.summary().p50, 0.0, 1e-12);
  EXPECT_NEAR(extremes.summary().p999, 9.223372e15, 9.223372e15 / 256);  // [us]: the top value's bucket
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_EQ(DurationHistogram{}.summary().count, 0u);
}

/// Truth sample k of a lockstep run: distinct values, stage stamps 1 us apart from 1 ms per step.
aftc_msgs::PlantTruth truth(unsigned long long k) {
  aftc_msgs::PlantTruth m;
  m.seq(k);
  m.t_s(k * 1e-3);
  m.zs_ddot(std::sin(0.01 * k));
  m.phi_ddot(0.1 * std::cos(0.02 * k));
  m.u_cmd({100.0 + k, -50.0});
  m.force(m.u_cmd());
  m.fault_n({k >= 500 ? 300.0 : 0.0, 0.0});
  m.f_hat_used({k >= 520 ? 0.3 : 0.0, 0.0});
  m.fault_detected(k >= 530);
  m.command_late(k % 97 == 0);
  m.command_latency_ns(40000 + static_cast<long long>(k % 13) * 1000);
  const long long t0 = 1000000000LL + static_cast<long long>(k) * 1000000;
  m.sample_stamp_ns(t0);
  m.ctrl_sample_received_ns(t0 + 30000);
  m.command_stamp_ns(t0 + 40000);
  m.command_received_ns(t0 + 70000);
  m.step_start_ns(t0 + 71000);
  m.step_end_ns(t0 + 90000);
  return m;
}

TEST(CaseRecorder, StreamsTheCsvAndTheMetricsOfTheRecordsWithoutKeepingThem) {
  const std::string dir = (std::filesystem::temp_directory_path() / "aftc_case_recorder").string();
  std::filesystem::create_directories(dir);
  Scenario s;
  SimCase c;
  CaseRecorderOptions o;
  o.csv_path = dir + "/case.csv";
  o.stamps_path = dir + "/stamps.csv";
  o.fault_unit_n = 1000.0;
  o.expected = 1000;
  CaseRecorder recorder(s, c, o);
  std::vector<SimRecord> records;
  for (unsigned long long k = 0; k < o.expected; ++k) {
    if (k == 600) continue;  // lost for good
    const aftc_msgs::PlantTruth m = truth(k);
    ASSERT_TRUE(recorder.add(m));
    records.push_back(to_record(m, o.fault_unit_n));
    if (k % 100 == 0) {
      ASSERT_TRUE(recorder.flush());
    }
  }
  EXPECT_EQ(recorder.samples(), 999u);
  const CaseRecording out = recorder.finish();
  EXPECT_TRUE(out.records.empty());  // not kept
  EXPECT_EQ(out.stats.samples, 999u);
  EXPECT_EQ(out.stats.missing_truth, 1u);
  EXPECT_EQ(out.stats.late_commands, 11u);  // k % 97 == 0 below 1000: 0, 97, ..., 970
  EXPECT_DOUBLE_EQ(out.stats.sensor_to_command_us.max, 52.0);
  ASSERT_TRUE(out.last);
  EXPECT_EQ(out.last->seq(), 999u);

  // The CSV is the one aftc-sim writes from the same records; the metrics those of the records.
  write_case_csv(dir + "/expected.csv", records);
  EXPECT_EQ(read_file(o.csv_path), read_file(dir + "/expected.csv"));
  const CaseMetrics m = compute_case_metrics(records, s, c);
  EXPECT_EQ(out.metrics.rms, m.rms);
  EXPECT_EQ(out.metrics.comfort.wk_rms, m.comfort.wk_rms);
  EXPECT_EQ(out.metrics.fault_front.rms_error, m.fault_front.rms_error);
  EXPECT_EQ(out.metrics.detection_delay_s, m.detection_delay_s);

  // Stages: every sample has its plant stages; a lockstep step only where its successor came
  // (not 599 -> 601, nor the last).
  const std::string stamps = read_file(o.stamps_path);
  EXPECT_EQ(std::count(stamps.begin(), stamps.end(), '\n'), 1000);  // header + 999
  EXPECT_EQ(out.stages.stages.at("plant_integrate").count, 999u);
  EXPECT_NEAR(out.stages.stages.at("plant_integrate").p50, 19.0, 19.0 / 256);
  EXPECT_EQ(out.stages.stages.at("step").count, 997u);
  EXPECT_NEAR(out.stages.stages.at("step").p50, 1000.0, 1000.0 / 256);
  EXPECT_EQ(out.stages.commands_late, 11u);
  std::filesystem::remove_all(dir);
}

TEST(CaseRecorder, KeepsTheRecordsWhenAskedAndNamesAFileItCannotWrite) {
  Scenario s;
  SimCase c;
  CaseRecorderOptions o;
  o.keep_records = true;
  o.expected = 3;
  CaseRecorder recorder(s, c, o);
  for (unsigned long long k = 0; k < 5; ++k) recorder.add(truth(k));  // beyond the case: not recorded
  const CaseRecording out = recorder.finish();
  ASSERT_EQ(out.records.size(), 3u);
  EXPECT_DOUBLE_EQ(out.records[2].t, 2e-3);
  EXPECT_EQ(out.stats.samples, 3u);

  o.csv_path = "/nonexistent-aftc-dir/case.csv";
  try {
    CaseRecorder bad(s, c, o);
    FAIL() << "no error for an unwritable CSV";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-aftc-dir/case.csv"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aftc::supervisor
