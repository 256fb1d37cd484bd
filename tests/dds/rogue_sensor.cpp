// Test tool: a misbehaving sensor writer. It learns the current run and sample index from the
// plant's samples, then publishes bad samples for the same vehicle: NaN, a deflection beyond the
// physical travel, and a duplicate of an old sequence number. Each breaks one rule only: the
// first two carry sequence numbers 50 and 51 samples ahead of the plant (new, in order, long
// before the plant's own samples of those numbers arrive), the third one 20 behind (old, with
// valid values). It prints the three sequence numbers.
//   aftc-test-rogue-sensor DOMAIN TOPIC_PREFIX QOS_FILE
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "aftc/dds/endpoint.hpp"
#include "aftc/dds/topics.hpp"

namespace aftc {
int rogue_main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s DOMAIN TOPIC_PREFIX QOS_FILE\n", argv[0]);
    return 2;
  }
  dds::ParticipantOptions o;
  o.domain_id = std::atoi(argv[1]);
  o.topic_prefix = argv[2];
  o.qos_file = argv[3];
  o.name = "rogue";
  dds::Participant p(o);
  std::mutex m;
  aftc_msgs::SensorSample last;
  std::atomic<int> seen{0};
  dds::Reader<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> reader(
      p, dds::topic::kSensor, "periodic_reader", [&](const aftc_msgs::SensorSample& s) {
        std::lock_guard<std::mutex> lock(m);
        last = s;
        ++seen;
      });
  // Offer the same 3 ms deadline as the plant: a writer offering none would not match the readers.
  dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> writer(p, dds::topic::kSensor, "periodic_writer", 1000.0, 1);
  // Its readers: the rogue's own sample reader (same participant), the observer's, the controller's.
  constexpr int kReaders = 3;
  for (int i = 0; i < 500 && (seen < 100 || writer.matched() < kReaders); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (seen < 100) {
    std::fprintf(stderr, "rogue: no samples from the plant\n");
    return 3;
  }
  if (writer.matched() < kReaders) {
    std::fprintf(stderr, "rogue: %d of the %d sensor readers (own, observer, controller) matched within 5 s\n",
                 writer.matched(), kReaders);
    return 3;
  }
  aftc_msgs::SensorSample base;  // the plant's newest sample, copied once: the rogue's own reader
  {                              // hears the bad samples too (same participant)
    std::lock_guard<std::mutex> lock(m);
    base = last;
  }
  const unsigned long long k = base.seq();
  const unsigned long long nan_seq = k + 50, travel_seq = k + 51, old_seq = k > 20 ? k - 20 : 0;
  aftc_msgs::SensorSample bad = base;
  bad.seq(nan_seq);
  bad.y()[0] = std::nan("");
  writer.write(bad);  // not finite
  bad = base;
  bad.seq(travel_seq);
  bad.y()[2] = 1.0;
  writer.write(bad);  // a 1 m deflection
  bad = base;
  bad.seq(old_seq);
  writer.write(bad);  // an old sequence number
  // Matched on this side does not mean matched on the readers' side yet (discovery runs both
  // ways): the samples count as delivered once every matched reader has acknowledged them.
  if (!writer.wait_acknowledged(10.0)) {
    std::fprintf(stderr, "rogue: the bad samples were not acknowledged by the %d matched readers within 10 s\n",
                 writer.matched());
    return 4;
  }
  std::printf("rogue: 3 bad samples sent around sample %llu of run %u: nan %llu travel %llu old %llu\n", k, bad.run_id(),
              nan_seq, travel_seq, old_seq);
  return 0;
}
}  // namespace aftc

int main(int argc, char** argv) { return aftc::rogue_main(argc, argv); }
