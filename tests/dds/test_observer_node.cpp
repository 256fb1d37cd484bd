// Tier 2: the observer node in process, fed over DDS by the test (own domain and topic prefix):
// samples lost in transport are bridged by the observer's own prediction (a short hole) or the
// estimate restarts at the first sample there (a long one); either way the observer goes on.
// The estimates must equal, bit for bit, the pure core run on the same data with the same rule.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "../common/process.hpp"
#include "aftc/dds/endpoint.hpp"
#include "aftc/dds/topics.hpp"
#include "observer_node.hpp"

using namespace std::chrono_literals;

namespace aftc {
namespace {

TEST(ObserverNodeInProcess, LostSamplesAreBridgedOrRestartedAndTheObserverGoesOn) {
  dds::ParticipantOptions o;
  o.domain_id = 195 + getpid() % 4;
  o.qos_file = std::string(AFTC_SOURCE_DIR) + "/deploy/qos/aftc_qos.xml";
  o.topic_prefix = "obsnode" + std::to_string(getpid());
  o.name = "observer";
  const DesignResult d = design(VehicleConfig{});
  dds::Participant node_participant(o);
  observer::ObserverNodeConfig config;
  observer::ObserverNode node(config, d, node_participant);
  std::atomic<bool> stop{false};
  std::thread runner([&] { node.run(stop); });

  o.name = "feeder";
  dds::Participant feeder(o);
  dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> samples(feeder, dds::topic::kSensor, "periodic_writer", 1000, 1);
  dds::Writer<aftc_msgs::ForceCommand, aftc_msgs::ForceCommandPubSubType> commands(feeder, dds::topic::kCommand, "periodic_writer", 1000, 1);
  std::mutex m;
  std::map<unsigned long long, std::array<double, 2>> estimates;
  dds::Reader<aftc_msgs::FaultEstimate, aftc_msgs::FaultEstimatePubSubType> reader(
      feeder, dds::topic::kEstimate, "periodic_reader", [&](const aftc_msgs::FaultEstimate& e) {
        std::lock_guard<std::mutex> lock(m);
        estimates[e.seq()] = {e.f_hat()[0], e.f_hat()[1]};
      });
  // Prepare run 7 (realtime) so that the observer starts at sample 0, and wait until its health
  // says it is prepared and every path is matched.
  dds::Writer<aftc_msgs::RunControl, aftc_msgs::RunControlPubSubType> control(feeder, dds::topic::kRunControl, "state_command_writer", 0, 1);
  std::atomic<unsigned> prepared_run{0}, refused_run{0};
  std::mutex reason_mutex;
  std::string refusal_reason;
  dds::Reader<aftc_msgs::ComponentHealth, aftc_msgs::ComponentHealthPubSubType> health(
      feeder, dds::topic::kHealth, "health_reader", [&](const aftc_msgs::ComponentHealth& h) {
        prepared_run = h.run_id();
        std::lock_guard<std::mutex> lock(reason_mutex);
        refusal_reason = h.refusal_reason();
        refused_run = h.refused_run_id();
      });
  aftc_msgs::RunControl rc;
  rc.vehicle_id(1);
  rc.action(static_cast<unsigned char>(dds::RunAction::Prepare));
  rc.timing(static_cast<unsigned char>(dds::Timing::Realtime));
  // A run at another rate than the observer's (1 kHz) is refused, and said so in the health.
  rc.run_id(6);
  rc.rate_hz(500.0);
  const auto refused_by = std::chrono::steady_clock::now() + 10s;
  while (refused_run != 6 && std::chrono::steady_clock::now() < refused_by) {
    control.write(rc);  // until the reader has matched and the observer has answered
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_EQ(refused_run.load(), 6u) << "a run control at 500 Hz was not refused";
  {
    std::lock_guard<std::mutex> lock(reason_mutex);
    EXPECT_NE(refusal_reason.find("500"), std::string::npos) << refusal_reason;
  }
  EXPECT_NE(prepared_run.load(), 6u);
  rc.run_id(7);
  rc.rate_hz(1000.0);
  control.write(rc);
  const auto matched_by = std::chrono::steady_clock::now() + 10s;
  while ((samples.matched() < 1 || commands.matched() < 1 || reader.matched() < 1 || prepared_run != 7) &&
         std::chrono::steady_clock::now() < matched_by) {
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_GE(samples.matched(), 1);
  ASSERT_EQ(prepared_run.load(), 7u) << "the observer did not prepare run 7";

  // Data: a measurement and a command per sample (smooth, deterministic); samples 20-22 (short
  // hole) and 40-99 (long hole) are never published.
  constexpr unsigned long long kSamples = 160;
  auto y_of = [](unsigned long long k) {
    const double t = k * 1e-3;
    return std::array<double, 4>{0.01 * std::sin(7 * t), 0.002 * std::cos(5 * t), 0.001 * std::sin(3 * t), 0.0015 * t};
  };
  auto u_of = [](unsigned long long k) { return std::array<double, 2>{100.0 + k, -50.0 + 0.5 * k}; };
  const std::set<unsigned long long> lost = [] {
    std::set<unsigned long long> s{20, 21, 22};
    for (unsigned long long k = 40; k < 100; ++k) s.insert(k);
    return s;
  }();
  for (unsigned long long k = 0; k < kSamples; ++k) {
    if (!lost.count(k)) {
      aftc_msgs::SensorSample s;
      s.vehicle_id(1);
      s.run_id(7);
      s.seq(k);
      s.t_s(k * 1e-3);
      s.stamp_ns(dds::monotonic_ns());
      s.y() = y_of(k);
      s.u_applied_prev() = k > 0 ? u_of(k - 1) : std::array<double, 2>{0, 0};
      samples.write(s);
    }
    aftc_msgs::ForceCommand c;
    c.vehicle_id(1);
    c.run_id(7);
    c.seq(k);
    c.u() = u_of(k);
    commands.write(c);
    std::this_thread::sleep_for(1ms);
  }
  const auto done_by = std::chrono::steady_clock::now() + 15s;
  while (std::chrono::steady_clock::now() < done_by) {
    {
      std::lock_guard<std::mutex> lock(m);
      if (estimates.count(kSamples - 2)) break;  // estimate k+1 needs command k; the last sample waits
    }
    std::this_thread::sleep_for(10ms);
  }
  stop = true;
  runner.join();

  // The same data through the pure core, with the documented rule.
  ObserverCore core(d, 1000);
  std::map<unsigned long long, std::array<double, 2>> expected;
  for (unsigned long long k = 0; k + 2 < kSamples; ++k) {
    if (k == 40) core.reset();  // 60 lost (> 10): the estimate restarts at the first sample there
    if (k >= 40 && k < 100) continue;
    const std::array<double, 4> y = lost.count(k) ? core.predicted_measurement() : y_of(k);
    ObserverOutput out;
    ASSERT_TRUE(core.step(y, u_of(k), out));
    expected[k + 1] = out.f_hat;
  }
  std::lock_guard<std::mutex> lock(m);
  ASSERT_TRUE(estimates.count(kSamples - 2)) << "the observer stopped after a hole: last estimate "
                                             << (estimates.empty() ? 0 : estimates.rbegin()->first);
  for (const auto& [seq, f] : expected) {
    ASSERT_TRUE(estimates.count(seq)) << "no estimate " << seq;
    EXPECT_EQ(estimates[seq][0], f[0]) << "estimate " << seq;
    EXPECT_EQ(estimates[seq][1], f[1]) << "estimate " << seq;
  }
  for (unsigned long long seq = 41; seq <= 100; ++seq) EXPECT_FALSE(estimates.count(seq)) << "estimate " << seq;
}

}  // namespace
}  // namespace aftc
