// Tier 2: the runner (components/common/runner.hpp) over in-process DDS: a sample that reaches a
// polled reader wakes the runner at once, also while the runner is busy polling (no lost
// wake-up), and a client is polled again at the time it names.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "../common/runner.hpp"
#include "aftc/dds/endpoint.hpp"
#include "aftc/dds/topics.hpp"

using namespace std::chrono_literals;

namespace aftc {
namespace {

dds::ParticipantOptions options(const std::string& name) {
  dds::ParticipantOptions o;
  o.domain_id = 203 + getpid() % 4;
  o.qos_file = std::string(AFTC_SOURCE_DIR) + "/deploy/qos/aftc_qos.xml";
  o.topic_prefix = "runner" + std::to_string(getpid());
  o.name = name;
  return o;
}

/// Takes the samples of a polled reader; each poll busy for `busy` (so samples arrive mid-poll).
class TakingClient final : public app::RunnerClient {
 public:
  using Reader = dds::Reader<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType>;
  TakingClient(Reader& reader, std::chrono::microseconds busy) : reader_(reader), busy_(busy) {}
  app::PollResult poll(long long now_ns) noexcept override {
    const std::size_t n = reader_.take(
        [&](const aftc_msgs::SensorSample& s, const auto&) { latency_us.push_back((now_ns - s.stamp_ns()) * 1e-3); }, scratch_);
    std::this_thread::sleep_for(busy_);
    if (n > 0) taken += n;
    return {n > 0, wake_at_ns};
  }
  void stopping() noexcept override { stopped = true; }
  std::vector<double> latency_us;
  std::atomic<std::size_t> taken{0};
  std::atomic<bool> stopped{false};
  long long wake_at_ns = 0;
  std::vector<long long> polls_ns;

 private:
  Reader& reader_;
  std::chrono::microseconds busy_;
  aftc_msgs::SensorSample scratch_;
};

TEST(Runner, EverySampleWakesItAtOnceAlsoWhileItIsBusy) {
  // The idle wait is 10 s: a sample taken within much less was taken because it woke the runner.
  // Each poll sleeps 300 us, and samples come every 500 us, so many arrive during a poll, the
  // moment at which a wake-up can be lost (the status reset by take).
  dds::Participant p(options("runner"));
  dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> writer(p, dds::topic::kSensor, "periodic_writer", 1000, 1);
  TakingClient::Reader reader(dds::Polled{}, p, dds::topic::kSensor, "periodic_reader", 1000);
  std::atomic<bool> stop{false};
  TakingClient client(reader, 300us);
  app::Runner runner(stop, 10.0);
  runner.watch(reader);
  runner.add(client);
  std::thread loop([&] { runner.run(); });
  constexpr int kSamples = 400;
  aftc_msgs::SensorSample s;
  for (int k = 0; k < kSamples; ++k) {
    s.seq(k);
    s.stamp_ns(dds::monotonic_ns());
    writer.write(s);
    std::this_thread::sleep_for(500us);
  }
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (client.taken < kSamples && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(1ms);
  stop = true;
  runner.wake();
  loop.join();
  ASSERT_EQ(client.taken.load(), static_cast<std::size_t>(kSamples)) << "samples left in the reader: a wake-up was lost";
  EXPECT_TRUE(client.stopped) << "stopping() was not called";
  const double worst = *std::max_element(client.latency_us.begin(), client.latency_us.end());
  EXPECT_LT(worst, 1e6) << "a sample waited " << worst << " us: only the 10 s idle wait took it";
}

TEST(Runner, AClientIsPolledAgainAtTheTimeItNames) {
  dds::Participant p(options("runner_timer"));
  TakingClient::Reader reader(dds::Polled{}, p, dds::topic::kSensor, "periodic_reader", 1000);
  std::atomic<bool> stop{false};
  TakingClient client(reader, 0us);
  client.wake_at_ns = dds::monotonic_ns() + 50'000'000;  // in 50 ms; the idle wait is 10 s
  app::Runner runner(stop, 10.0);
  runner.add(client);
  const long long started = dds::monotonic_ns();
  std::thread loop([&] { runner.run(); });
  while (dds::monotonic_ns() < client.wake_at_ns + 2'000'000'000LL && runner.polls() < 2) std::this_thread::sleep_for(1ms);
  const unsigned long long polls = runner.polls();
  const long long seen_ns = dds::monotonic_ns();
  stop = true;
  runner.wake();
  loop.join();
  EXPECT_GE(polls, 2u) << "not polled again at the time it named";
  EXPECT_LT(seen_ns - started, 1'000'000'000LL) << "polled again only after the idle wait";
}

}  // namespace
}  // namespace aftc
