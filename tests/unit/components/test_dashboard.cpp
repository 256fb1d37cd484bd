// The dashboard's pure parts (components/supervisor/dashboard/): min/max decimation keeps a
// one-sample spike, a new run starts over; the control requests' refusals and reasons; the
// listen address and token rules; a recorded run directory read by column name, with errors
// naming file, line and column.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "aftc/config/config_error.hpp"
#include "supervisor/dashboard/dashboard_config.hpp"
#include "supervisor/dashboard/decimator.hpp"
#include "supervisor/dashboard/replay.hpp"
#include "supervisor/dashboard/requests.hpp"
#include "supervisor/fault_request.hpp"
#include "../config_fixture.hpp"

using namespace aftc;
using namespace aftc::supervisor;
using namespace aftc::supervisor::dashboard;

namespace {
Sample constant(double v) {
  Sample s;
  s.fill(v);
  return s;
}
constexpr long long kNone = std::numeric_limits<long long>::min();
}  // namespace

TEST(DashboardDecimator, KeepsAOneSampleSpikeAsTheBucketMaximum) {
  Decimator d(0.01, 100);
  for (int k = 0; k < 100; ++k) {  // 1 kHz for 0.1 s: 10 buckets of 10 samples
    Sample s = constant(1.0);
    if (k == 37) s[kZsDdot] = 50.0;
    if (k == 64) s[kDeflF] = -3.0;
    d.add(k * 1e-3, s, k == 12);
  }
  d.flush();
  const auto b = d.since(kNone, 100);
  ASSERT_EQ(b.size(), 10u);
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(b[i].count, 10u) << i;
    EXPECT_EQ(b[i].index, static_cast<long long>(i));
  }
  EXPECT_DOUBLE_EQ(b[3].max[kZsDdot], 50.0);
  EXPECT_DOUBLE_EQ(b[3].min[kZsDdot], 1.0);
  EXPECT_DOUBLE_EQ(b[3].sum[kZsDdot] / 10, (9 + 50.0) / 10);
  EXPECT_DOUBLE_EQ(b[6].min[kDeflF], -3.0);
  EXPECT_EQ(b[1].late, 1u);
  EXPECT_EQ(b[2].late, 0u);
}

TEST(DashboardDecimator, SinceGivesOnlyNewCompletedBucketsAndAtMostTheNewest) {
  Decimator d(0.01, 5);
  for (int k = 0; k < 75; ++k) d.add(k * 1e-3, constant(k), false);
  // Bucket 7 (t 0.070..0.074) is still open; 8 buckets completed, the newest 5 kept.
  EXPECT_EQ(d.last_index(), 6);
  auto b = d.since(kNone, 100);
  ASSERT_EQ(b.size(), 5u);
  EXPECT_EQ(b.front().index, 2);
  EXPECT_EQ(d.since(4, 100).size(), 2u);
  EXPECT_TRUE(d.since(6, 100).empty());
  b = d.since(kNone, 2);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b.front().index, 5);
}

TEST(DashboardDecimator, TimeGoingBackStartsOverWithANewGeneration) {
  Decimator d(0.01, 100);
  for (int k = 0; k < 50; ++k) d.add(k * 1e-3, constant(1), false);
  const unsigned g = d.generation();
  d.add(0.0, constant(2), false);  // a new run from t = 0
  EXPECT_NE(d.generation(), g);
  EXPECT_TRUE(d.since(kNone, 100).empty());
  d.add(0.011, constant(2), false);
  const auto b = d.since(kNone, 100);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_DOUBLE_EQ(b[0].max[0], 2.0);
}

TEST(DashboardDecimator, ARowHasTimeCountLateAndMinMeanMaxWithNullsForUnrecordedChannels) {
  Decimator d(0.01, 10);
  Sample s = constant(4.0);
  s[kRoundTripUs] = std::nan("");
  d.add(0.0, s, false);
  d.flush();
  const auto row = to_row(d.since(kNone, 10).at(0));
  ASSERT_EQ(row.size(), 3u + 3u * kChannelCount);
  EXPECT_EQ(row[1], 1);
  EXPECT_EQ(row[3], 4.0);
  EXPECT_EQ(row[5], 4.0);
  EXPECT_TRUE(row[3 + 3 * kRoundTripUs].is_null());
}

TEST(DashboardRequests, RefusesMalformedJsonUnknownFieldsAndWrongTypesWithTheReason) {
  RequestError e;
  EXPECT_FALSE(parse_fault_body("{\"kind\": ", false, e));
  EXPECT_NE(e.reason.find("malformed JSON"), std::string::npos) << e.reason;
  EXPECT_FALSE(parse_fault_body("[1]", false, e));
  EXPECT_NE(e.reason.find("JSON object"), std::string::npos);
  EXPECT_FALSE(parse_fault_body(R"({"kind": "offset", "force": 3})", false, e));
  EXPECT_NE(e.reason.find("unknown field 'force'"), std::string::npos) << e.reason;
  EXPECT_FALSE(parse_fault_body(R"({"kind": "offset", "value": "abc"})", false, e));
  EXPECT_NE(e.reason.find("'value' must be a finite number"), std::string::npos) << e.reason;
  EXPECT_FALSE(parse_fault_body(R"({"value": 3})", false, e));
  EXPECT_NE(e.reason.find("'kind' is required"), std::string::npos);
  EXPECT_FALSE(parse_fault_body(R"({"kind": "offset"})", true, e));  // clear takes no kind
  const auto r = parse_fault_body(R"({"actuator": "rear", "kind": "ramp", "value": 50, "at": 2.5, "id": "x"})", false, e);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->actuator, "rear");
  EXPECT_EQ(r->value, 50);
  EXPECT_EQ(r->at_s, 2.5);
  const auto c = parse_fault_body(R"({"actuator": "front"})", true, e);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, "clear");
}

TEST(DashboardRequests, ModeNeedsAKnownControllerOrCompensation) {
  RequestError e;
  EXPECT_FALSE(parse_mode_body("{}", e));
  EXPECT_FALSE(parse_mode_body(R"({"controller": "III"})", e));
  EXPECT_NE(e.reason.find("controller 'III'"), std::string::npos);
  EXPECT_FALSE(parse_mode_body(R"({"compensation": "maybe"})", e));
  const auto m = parse_mode_body(R"({"compensation": "off"})", e);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->compensation, "off");
  EXPECT_TRUE(m->controller.empty());
  // The wheelbase preview's believed speed and on/off.
  const auto s = parse_mode_body(R"({"speed_kmh": 40, "preview": "on"})", e);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->speed_kmh, 40.0);
  EXPECT_EQ(s->preview, "on");
  EXPECT_FALSE(parse_mode_body(R"({"speed_kmh": 0})", e));
  EXPECT_NE(e.reason.find("speed_kmh"), std::string::npos);
  EXPECT_FALSE(parse_mode_body(R"({"speed_kmh": "fast"})", e));
  EXPECT_FALSE(parse_mode_body(R"({"preview": "maybe"})", e));
  EXPECT_NE(e.reason.find("preview 'maybe'"), std::string::npos);
}

TEST(FaultRequest, SameChecksAsTheCliWithTheReason) {
  std::string error;
  FaultRequest r;
  r.kind = "loss";
  r.value = 1.5;
  EXPECT_FALSE(make_fault_event(r, 50, error));
  EXPECT_NE(error.find("effectiveness"), std::string::npos) << error;
  r.kind = "melt";
  EXPECT_FALSE(make_fault_event(r, 50, error));
  EXPECT_NE(error.find("kind 'melt'"), std::string::npos);
  r.kind = "offset";
  r.actuator = "middle";
  EXPECT_FALSE(make_fault_event(r, 50, error));
  EXPECT_NE(error.find("actuator 'middle'"), std::string::npos);
  r.actuator = "front";
  r.unit = "paper";
  r.value = 6;
  const auto e = make_fault_event(r, 50, error);
  ASSERT_TRUE(e);
  EXPECT_DOUBLE_EQ(e->value, 300);
  EXPECT_EQ(e->actuator, Actuator::Front);
  EXPECT_EQ(describe(*e), "front offset value 300 now");
  r.id = std::string(40, 'x');
  EXPECT_FALSE(make_fault_event(r, 50, error));
}

TEST(DashboardConfig, LoopbackByDefaultAndATokenForAnyOtherAddress) {
  EXPECT_TRUE(parse_listen("127.0.0.1:8080").loopback);
  EXPECT_TRUE(parse_listen("localhost:0").loopback);
  EXPECT_FALSE(parse_listen("0.0.0.0:8080").loopback);
  EXPECT_THROW(parse_listen("127.0.0.1"), ConfigError);
  EXPECT_THROW(parse_listen("127.0.0.1:70000"), ConfigError);
  EXPECT_THROW(parse_listen("example.org:80"), ConfigError);
  DashboardConfig c;
  c.listen = "0.0.0.0:8080";
  try {
    validate(c);
    FAIL() << "a non-loopback address without a token was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--token-file"), std::string::npos) << e.what();
  }
  const auto dir = test::temp_dir("aftc_dashboard_token");
  std::ofstream(dir / "short") << "abc\n";
  EXPECT_THROW(read_token((dir / "short").string()), ConfigError);
  std::ofstream(dir / "good") << "  0123456789abcdef0123  \nsecond line\n";
  EXPECT_EQ(read_token((dir / "good").string()), "0123456789abcdef0123");
}

namespace {
std::filesystem::path write_run(const std::string& csv) {
  const auto dir = test::temp_dir("aftc_dashboard_run");  // tests run in parallel processes (ctest -j)
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "report.json") << R"({"fault_unit_n": 50, "cases": [{"name": "II_fault", "csv": "II_fault.csv"}]})";
  std::ofstream(dir / "II_fault.csv") << csv;
  return dir;
}
const char* kHeader = "t,zs_ddot,phi_ddot,defl_f,defl_r,u_f,u_r,uN_f,uN_r,uC_f,uC_r,f_f,f_r,fhat_f,fhat_r,command_late,stamp_ns\n";
}  // namespace

TEST(DashboardReplay, ReadsARunByColumnNameAndZoomsWithFinerBuckets) {
  std::string csv = kHeader;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 1e-3;
    csv += std::to_string(t) + (k == 500 ? ",9" : ",1") + ",0,0,0,0,0,0,0,0,0,2,0,2,0,0,0\n";
  }
  const RecordedRun run(write_run(csv).string());
  ASSERT_EQ(run.cases().size(), 1u);
  nlohmann::json out;
  EXPECT_FALSE(run.decimate("nope", 0, 0, 100, out));
  ASSERT_TRUE(run.decimate("II_fault", 0, 0, 100, out));
  const auto& rows = out["rows"];
  EXPECT_GE(rows.size(), 95u);
  EXPECT_LE(rows.size(), 102u);
  double spike = 0, fault = 0;
  for (const auto& r : rows) {
    spike = std::max(spike, r[3 + 3 * kZsDdot + 2].get<double>());
    fault = std::max(fault, r[3 + 3 * kFaultF + 2].get<double>());
    EXPECT_TRUE(r[3 + 3 * kRoundTripUs].is_null());  // not in this recording
  }
  EXPECT_EQ(spike, 9);    // one sample of 1001, kept by min/max
  EXPECT_EQ(fault, 100);  // fault units x 50 N
  ASSERT_TRUE(run.decimate("II_fault", 0.4, 0.6, 100, out));
  EXPECT_NEAR(out["width_s"].get<double>(), 0.002, 1e-9);
  EXPECT_GE(out["rows"].front()[0].get<double>(), 0.39);
  EXPECT_LE(out["rows"].back()[0].get<double>(), 0.61);
}

TEST(DashboardReplay, ErrorsNameTheFileLineAndColumn) {
  std::string csv = std::string(kHeader) + "0.0,1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n0.001,abc,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  try {
    RecordedRun run(write_run(csv).string());
    FAIL() << "a bad number was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("II_fault.csv"), std::string::npos) << what;
    EXPECT_NE(what.find("line 3, column zs_ddot"), std::string::npos) << what;
    EXPECT_NE(what.find("'abc'"), std::string::npos) << what;
  }
  try {
    RecordedRun run(write_run("t,zs_ddot\n0,1\n").string());
    FAIL() << "a CSV without the plotted columns was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no column"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RecordedRun("/nonexistent/run"), ConfigError);
}

TEST(DashboardReplay, TheRoundTripOfARunOverDdsComesFromItsStamps) {
  std::string csv = kHeader;
  for (int k = 0; k < 4; ++k) csv += std::to_string(k * 1e-3) + ",1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  const auto dir = write_run(csv);
  std::ofstream(dir / "report.json") << R"({"fault_unit_n": 50, "rate_hz": 1000, "cases": [{"name": "II_fault", "csv": "II_fault.csv"}]})";
  std::filesystem::create_directories(dir / "stamps");
  // Sample 2's command came after its budget (received 0); sample 3's truth carries its arrival.
  std::ofstream(dir / "stamps" / "II_fault.csv") << "seq,sample_stamp_ns,command_received_ns,late_command_received_ns\n"
                                                 << "0,1000000,1150000,0\n1,2000000,2120000,0\n2,3000000,0,0\n3,4000000,4100000,4500000\n";
  const RecordedRun run(dir.string());
  EXPECT_TRUE(run.has_round_trip());
  const auto& s = run.cases().at("II_fault").samples;
  EXPECT_DOUBLE_EQ(s[0][kRoundTripUs], 150);
  EXPECT_DOUBLE_EQ(s[1][kRoundTripUs], 120);
  EXPECT_TRUE(std::isnan(s[2][kRoundTripUs]));   // not at the plant within its budget
  EXPECT_DOUBLE_EQ(s[3][kRoundTripUs], 1500);   // the late one (4.5 ms - 3 ms), longer than its own 100 us
  std::ofstream(dir / "stamps" / "II_fault.csv") << "seq,sample_stamp_ns\n0,1\n";
  try {
    RecordedRun bad(dir.string());
    FAIL() << "stamps without command_received_ns accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("command_received_ns"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stamps/II_fault.csv"), std::string::npos) << e.what();
  }
}
