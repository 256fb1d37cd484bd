// Tier 2: in-process DDS tests (own domain id and topic prefix per test). Types round trip, the
// QoS profiles give the intended policies, bad profiles fail clearly, missed deadlines are
// counted on both sides when a writer stops.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>
#include <thread>

#include "aftc/dds/convert.hpp"
#include "aftc/dds/endpoint.hpp"
#include "aftc/dds/topics.hpp"

using namespace std::chrono_literals;

// Inside namespace aftc so that `dds` names aftc::dds (a global `dds` from Fast DDS is ambiguous).
namespace aftc {
namespace {

int test_domain(int offset) { return 150 + (getpid() % 40) + offset; }

dds::ParticipantOptions options(int offset, const std::string& name) {
  dds::ParticipantOptions o;
  o.domain_id = test_domain(offset);
  o.qos_file = std::string(AFTC_SOURCE_DIR) + "/deploy/qos/aftc_qos.xml";
  o.name = name;
  o.topic_prefix = "test" + std::to_string(getpid()) + "_" + std::to_string(offset);
  return o;
}

template <class Pred>
bool wait_for(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(2ms);
  }
  return true;
}

}  // namespace

TEST(DdsInProcess, SensorSampleRoundTrip) {
  dds::Participant a(options(0, "writer")), b(options(0, "reader"));
  std::atomic<int> got{0};
  aftc_msgs::SensorSample last;
  std::mutex m;
  dds::Reader<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> reader(
      b, dds::topic::kSensor, "periodic_reader", [&](const aftc_msgs::SensorSample& s) {
        std::lock_guard<std::mutex> lock(m);
        last = s;
        ++got;
      });
  dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> writer(a, dds::topic::kSensor, "periodic_writer", 1000.0, 7);
  ASSERT_TRUE(wait_for([&] { return writer.matched() > 0 && reader.matched() > 0; }, 5000ms));
  aftc_msgs::SensorSample s;
  s.vehicle_id(7);
  s.run_id(3);
  s.seq(123456789012ULL);
  s.t_s(1.25);
  s.stamp_ns(42);
  s.y() = {0.1, -0.2, 0.003, -0.004};
  ASSERT_TRUE(writer.write(s));
  ASSERT_TRUE(wait_for([&] { return got.load() > 0; }, 2000ms));
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(last.vehicle_id(), 7u);
  EXPECT_EQ(last.run_id(), 3u);
  EXPECT_EQ(last.seq(), 123456789012ULL);
  EXPECT_EQ(last.t_s(), 1.25);
  EXPECT_EQ(last.y(), s.y());
}

TEST(DdsInProcess, FaultCommandConversionRoundTrip) {
  FaultEvent e{2.5, Actuator::Rear, FaultKind::Loss, 0.4, "abc"};
  const aftc_msgs::FaultCommand c = dds::to_fault_command(e, 9, 11);
  FaultEvent back;
  EXPECT_FALSE(dds::to_fault_event(c, back));
  EXPECT_EQ(back.time_s, 2.5);
  EXPECT_EQ(back.actuator, Actuator::Rear);
  EXPECT_EQ(back.kind, FaultKind::Loss);
  EXPECT_EQ(back.value, 0.4);
  EXPECT_EQ(back.id, "abc");
  aftc_msgs::FaultCommand bad = c;
  bad.actuator(7);
  EXPECT_NE(dds::to_fault_event(bad, back).value_or("").find("actuator"), std::string::npos);
  bad = c;
  bad.value(1.5);  // effectiveness > 1
  EXPECT_TRUE(dds::to_fault_event(bad, back));
}

TEST(DdsInProcess, ProfilesGiveTheIntendedQos) {
  dds::Participant p(options(1, "qos"));
  using namespace eprosima::fastdds::dds;
  const DataWriterQos periodic = p.writer_qos("periodic_writer");
  EXPECT_EQ(periodic.reliability().kind, RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(periodic.durability().kind, VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(periodic.history().kind, KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(periodic.history().depth, 16);
  EXPECT_EQ(periodic.deadline().period, eprosima::fastrtps::c_TimeInfinite);  // derived from the rate in code
  const DataWriterQos fault = p.writer_qos("fault_command_writer");
  EXPECT_EQ(fault.reliability().kind, RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(fault.durability().kind, TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(fault.history().depth, 64);
  const DataReaderQos state = p.reader_qos("state_command_reader");
  EXPECT_EQ(state.durability().kind, TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(state.history().depth, 1);
  const DataReaderQos health = p.reader_qos("health_reader");
  EXPECT_EQ(health.deadline().period.to_ns(), 500000000LL);
  // The recorder's truth keeps its depth, 256 batches: the resource limits per vehicle are not
  // Fast DDS's default 400 samples, which cut a deeper history to 400 and lost steps of a fast
  // lockstep run.
  const DataWriterQos truth = p.writer_qos("truth_batch_writer");
  EXPECT_EQ(truth.history().depth, 256);
  EXPECT_GE(truth.resource_limits().max_samples_per_instance, truth.history().depth);
  const DataReaderQos recorder = p.reader_qos("truth_batch_reader");
  EXPECT_EQ(recorder.history().depth, 256);
  EXPECT_GE(recorder.resource_limits().max_samples_per_instance, recorder.history().depth);
  // The dashboard's truth reader: best effort, so that the plant's writer never resends to it.
  const DataReaderQos dashboard = p.reader_qos("dashboard_truth_batch_reader");
  EXPECT_EQ(dashboard.reliability().kind, BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(dashboard.history().depth, 16);
  // Derived deadlines: 3 periods, never below 3 ms (2.9.1 rounds timers to whole ms).
  EXPECT_EQ(dds::derived_deadline(1000.0).to_ns(), 3000000LL);
  EXPECT_EQ(dds::derived_deadline(5000.0).to_ns(), 3000000LL);
  EXPECT_EQ(dds::derived_deadline(100.0).to_ns(), 30000000LL);
  dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> w(p, dds::topic::kSensor, "periodic_writer", 1000.0, 1);
  EXPECT_TRUE(w.info().deadline_derived);
  EXPECT_DOUBLE_EQ(w.info().deadline_ms, 3.0);
  EXPECT_THROW(p.writer_qos("no_such_profile"), dds::DdsError);
  eprosima::fastdds::dds::DomainParticipantQos pq;
  ASSERT_EQ(p.get()->get_qos(pq), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  EXPECT_TRUE(pq.allocation().send_buffers.dynamic);
  EXPECT_EQ(pq.wire_protocol().builtin.discovery_config.leaseDuration.seconds, 5);
  EXPECT_FALSE(pq.transport().use_builtin_transports);  // loopback UDP only
}

TEST(DdsInProcess, BadProfilesFileFailsClearly) {
  dds::ParticipantOptions o = options(2, "bad");
  o.qos_file = testing::TempDir() + "/broken_qos.xml";
  std::ofstream(o.qos_file) << "<dds><profiles><participant profile_name=\"x\"><rtps><bogus/></rtps></participant>";
  try {
    dds::Participant p(o);
    FAIL() << "a malformed profiles file was accepted";
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("broken_qos.xml"), std::string::npos) << e.what();
  }
  o.qos_file = "/nonexistent/qos.xml";
  EXPECT_THROW(dds::Participant p(o), dds::DdsError);
  o = options(2, "bad");
  o.participant_profile = "not_there";
  EXPECT_THROW(dds::Participant p(o), dds::DdsError);
}

TEST(DdsInProcess, StoppedWriterProducesCountedDeadlineMisses) {
  dds::Participant a(options(3, "writer")), b(options(3, "reader"));
  std::atomic<int> got{0};
  dds::Reader<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> reader(
      b, dds::topic::kSensor, "periodic_reader", [&](const aftc_msgs::SensorSample&) { ++got; }, 1000.0);
  dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> writer(a, dds::topic::kSensor, "periodic_writer", 1000.0, 1);
  ASSERT_TRUE(wait_for([&] { return writer.matched() > 0 && reader.matched() > 0; }, 5000ms));
  aftc_msgs::SensorSample s;
  s.vehicle_id(1);
  for (int k = 0; k < 200; ++k) {  // 0.2 s at 1 kHz: no misses expected while it flows
    s.seq(k);
    writer.write(s);
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(wait_for([&] { return got.load() >= 190; }, 2000ms));
  const auto reader_before = reader.deadline_missed();
  std::this_thread::sleep_for(100ms);  // the writer stops: 3 ms deadline
  EXPECT_GT(reader.deadline_missed(), reader_before);
  EXPECT_GE(reader.deadline_missed(), 5u);
  EXPECT_GE(writer.deadline_missed(), 5u);
}

// A composed process hands its loop samples over in its own thread and writes them on DDS only
// while a reader outside it is matched: without one, write_if_read writes nothing (its offered
// deadline never starts, where a plain write's does); a reader that matches gets what follows.
TEST(DdsInProcess, WriteIfReadWritesOnlyWhileAReaderIsMatched) {
  dds::Participant a(options(12, "writer")), b(options(12, "reader"));
  using SensorWriter = dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType>;
  SensorWriter unread(a, dds::topic::kSensor, "periodic_writer", 1000.0, 2);
  SensorWriter plain(a, dds::topic::kSensor, "periodic_writer", 1000.0, 3);
  aftc_msgs::SensorSample s;
  for (int k = 0; k < 5; ++k) {
    s.seq(k);
    EXPECT_TRUE(unread.write_if_read(s));
    EXPECT_TRUE(plain.write(s));
  }
  std::this_thread::sleep_for(50ms);  // 3 ms deadlines
  EXPECT_EQ(unread.deadline_missed(), 0u) << "a writer without readers wrote";
  EXPECT_GE(plain.deadline_missed(), 5u) << "a plain write did not start the offered deadline (the check above means nothing)";
  std::atomic<int> got{0};
  dds::Reader<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> reader(
      b, dds::topic::kSensor, "periodic_reader", [&](const aftc_msgs::SensorSample&) { ++got; }, 0.0, 2);
  ASSERT_TRUE(wait_for([&] { return unread.matched() > 0 && reader.matched() > 0; }, 5000ms));
  s.vehicle_id(2);
  for (int k = 5; k < 10; ++k) {
    s.seq(k);
    EXPECT_TRUE(unread.write_if_read(s));
  }
  EXPECT_TRUE(wait_for([&] { return got.load() == 5; }, 2000ms)) << got.load() << " of 5 samples after the match";
}

}  // namespace aftc

namespace aftc {
// A reader callback that throws (e.g. no memory for a sample) drops that sample only: counted on
// the participant (health callback_errors), reported through the hook with the reason, and the
// reader goes on delivering the next samples.
TEST(DdsInProcess, ACallbackThatThrowsDropsOnlyThatSampleAndIsReported) {
  std::mutex m;
  std::vector<std::string> reported;
  dds::ParticipantOptions ro = options(9, "reader");
  ro.on_callback_error = [&](const char* what) {
    std::lock_guard<std::mutex> lock(m);
    reported.emplace_back(what);
  };
  dds::Participant a(options(9, "writer")), b(ro);
  std::atomic<int> handled{0};
  dds::Reader<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> reader(
      b, dds::topic::kSensor, "periodic_reader", [&](const aftc_msgs::SensorSample& s) {
        if (s.seq() == 1) throw std::runtime_error("sample 1 cannot be handled");
        ++handled;
      });
  dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> writer(a, dds::topic::kSensor, "periodic_writer", 1000.0, 1);
  ASSERT_TRUE(wait_for([&] { return writer.matched() > 0 && reader.matched() > 0; }, 5000ms));
  aftc_msgs::SensorSample s;
  s.vehicle_id(1);
  for (unsigned long long k = 0; k < 3; ++k) {
    s.seq(k);
    ASSERT_TRUE(writer.write(s));
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(wait_for([&] { return handled.load() == 2 && b.callback_errors() == 1; }, 2000ms))
      << "handled " << handled.load() << ", errors " << b.callback_errors();
  EXPECT_EQ(reader.callback_errors(), 1u);
  std::lock_guard<std::mutex> lock(m);
  ASSERT_EQ(reported.size(), 1u);
  EXPECT_EQ(reported[0], "sample 1 cannot be handled");
}
}  // namespace aftc

namespace aftc {
// A vehicle's endpoints are in its partition vehicle_<id>: a reader of vehicle 1 matches vehicle
// 1's writer only, a reader of every vehicle (vehicle_*) matches both vehicles' writers, and a
// writer of no vehicle (the default partition) matches none of them.
TEST(DdsInProcess, AVehicleMatchesOnlyItsOwnPartitionAndAMonitorMatchesEvery) {
  dds::Participant a(options(4, "writers")), b(options(4, "readers"));
  using SampleReader = dds::Reader<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType>;
  using SampleWriter = dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType>;
  std::atomic<int> got_one{0}, got_all{0};
  SampleReader vehicle_one(b, dds::topic::kSensor, "periodic_reader", [&](const aftc_msgs::SensorSample&) { ++got_one; }, 0, 1);
  SampleReader every(b, dds::topic::kSensor, "periodic_reader", [&](const aftc_msgs::SensorSample&) { ++got_all; });
  SampleWriter one(a, dds::topic::kSensor, "periodic_writer", 0, 1);
  SampleWriter two(a, dds::topic::kSensor, "periodic_writer", 0, 2);
  SampleWriter none(a, dds::topic::kSensor, "periodic_writer", 0, std::nullopt);
  ASSERT_TRUE(wait_for([&] { return one.matched() == 2 && two.matched() == 1; }, 5000ms))
      << "vehicle 1's writer matched " << one.matched() << ", vehicle 2's " << two.matched();
  std::this_thread::sleep_for(300ms);  // discovery settled: nothing more matches
  EXPECT_EQ(one.matched(), 2);   // its own vehicle's reader and the monitor
  EXPECT_EQ(two.matched(), 1);   // the monitor only
  EXPECT_EQ(none.matched(), 0);  // no aftc reader is in the default partition
  EXPECT_EQ(vehicle_one.matched(), 1);
  EXPECT_EQ(every.matched(), 2);
  aftc_msgs::SensorSample s;
  s.vehicle_id(1);
  ASSERT_TRUE(one.write(s));
  s.vehicle_id(2);
  ASSERT_TRUE(two.write(s));
  ASSERT_TRUE(wait_for([&] { return got_all.load() == 2 && got_one.load() == 1; }, 2000ms))
      << "vehicle 1's reader got " << got_one.load() << ", the monitor " << got_all.load();
  EXPECT_EQ(dds::vehicle_partition(12), "vehicle_12");
}
}  // namespace aftc
