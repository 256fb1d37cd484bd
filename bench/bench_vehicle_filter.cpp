// aftc-bench-vehicle-filter: how a fleet's vehicles keep to their own samples, measured. N
// vehicles' sensor streams (SensorSample at 1 kHz each, aftc's periodic QoS profiles) go from one
// process to N readers in another, one per vehicle, which echo their own vehicle's samples back;
// the first process times the round trips. Three ways to give a reader only its vehicle:
//   filter    : aftc's content filter on vehicle_id (kVehicleFilterClass; writer-side between
//               aftc participants: a writer does not send a reader the other vehicles' samples)
//   partition : one publisher and one subscriber per vehicle, in the partition "vehicle_<id>":
//               only the vehicle's own endpoints match
//   none      : every reader hears every vehicle and drops the others' samples itself
//
//   aftc-bench-vehicle-filter echo  --mode M --vehicles N [--domain D --qos FILE --topic-prefix P --seconds S]
//   aftc-bench-vehicle-filter drive --mode M --vehicles N [same]
// Each prints one JSON line: its CPU (user + system) over the measured span in cores, and, for
// drive, the round trips (p50, p99, max over all vehicles, us) and the samples without an echo;
// for echo, the samples it received for other vehicles. Not a test: figures, see bench/RESULTS.md.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <ctime>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "aftc/dds/participant.hpp"
#include "aftc/dds/topics.hpp"

namespace aftc::bench {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Sample = aftc_msgs::SensorSample;

struct Options {
  std::string role, mode = "filter", qos_file, topic_prefix = "aftc_vf";
  int domain = 95;
  unsigned vehicles = 8;
  double seconds = 10.0;
};

std::atomic<bool> g_stop{false};

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Calls `on_sample` for every sample a reader takes, from Fast DDS's receive thread.
class TakeAll final : public fdds::DataReaderListener {
 public:
  explicit TakeAll(std::function<void(const Sample&)> on_sample) : on_sample_(std::move(on_sample)) {}
  void on_data_available(fdds::DataReader* reader) noexcept override {
    Sample s;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(s);
    }
  }

 private:
  std::function<void(const Sample&)> on_sample_;
};

/// One vehicle's writer on `topic` and reader on `back`, in its partition, or through the filter.
struct VehicleEnds {
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  fdds::DataWriter* writer = nullptr;
  fdds::DataReader* reader = nullptr;
  std::unique_ptr<TakeAll> listener;
};

class Fleet {
 public:
  Fleet(const Options& o, const char* out, const char* in)
      : o_(o), p_([&] {
          dds::ParticipantOptions po;
          po.domain_id = o.domain;
          po.qos_file = o.qos_file;
          po.name = "bench_vehicle_filter_" + o.role;
          po.topic_prefix = o.topic_prefix;
          return po;
        }()),
        type_(new aftc_msgs::SensorSamplePubSubType()),
        out_(p_.topic(out, type_)),
        in_name_(in) {}

  ~Fleet() {
    for (auto& e : ends_) {
      if (e.reader) e.subscriber->delete_datareader(e.reader);
      if (e.writer) e.publisher->delete_datawriter(e.writer);
      if (e.subscriber != p_.subscriber()) p_.get()->delete_subscriber(e.subscriber);
      if (e.publisher != p_.publisher()) p_.get()->delete_publisher(e.publisher);
    }
  }

  /// Vehicle `id`'s ends; `on_sample(sample)` for what its reader takes.
  VehicleEnds& add(unsigned id, std::function<void(const Sample&)> on_sample) {
    VehicleEnds e;
    e.publisher = p_.publisher();
    e.subscriber = p_.subscriber();
    if (o_.mode == "partition") {
      fdds::PublisherQos pq = fdds::PUBLISHER_QOS_DEFAULT;
      pq.partition().push_back(("vehicle_" + std::to_string(id)).c_str());
      fdds::SubscriberQos sq = fdds::SUBSCRIBER_QOS_DEFAULT;
      sq.partition().push_back(("vehicle_" + std::to_string(id)).c_str());
      e.publisher = p_.get()->create_publisher(pq);
      e.subscriber = p_.get()->create_subscriber(sq);
    }
    fdds::TopicDescription* in = o_.mode == "filter" ? p_.vehicle_topic(in_name_, type_, id) : p_.topic(in_name_, type_);
    e.listener = std::make_unique<TakeAll>(std::move(on_sample));
    e.writer = e.publisher->create_datawriter(out_, p_.writer_qos("periodic_writer"));
    e.reader = e.subscriber->create_datareader(in, p_.reader_qos("periodic_reader"), e.listener.get());
    if (!e.publisher || !e.subscriber || !e.writer || !e.reader) throw dds::DdsError("cannot create vehicle " + std::to_string(id) + "'s endpoints");
    ends_.push_back(std::move(e));
    return ends_.back();
  }

  /// Waits until every reader and writer has matched (bounded): true if they did.
  bool matched(double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < until && !g_stop) {
      bool all = true;
      for (auto& e : ends_) {
        fdds::PublicationMatchedStatus pm;
        fdds::SubscriptionMatchedStatus sm;
        e.writer->get_publication_matched_status(pm);
        e.reader->get_subscription_matched_status(sm);
        all = all && pm.current_count > 0 && sm.current_count > 0;
      }
      if (all) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

 private:
  Options o_;
  dds::Participant p_;
  fdds::TypeSupport type_;
  fdds::Topic* out_;
  std::string in_name_;
  std::vector<VehicleEnds> ends_;
};

/// The readers for each vehicle: echo its own samples, count the others'.
int echo(const Options& o) {
  Fleet fleet(o, "vf_pong", "vf_ping");
  std::atomic<unsigned long long> foreign{0}, echoed{0};
  std::atomic<double> cpu0{-1.0};  // CPU and wall time at the first sample: the span is the drive's
  std::atomic<long long> t0_ns{0};
  std::vector<fdds::DataWriter*> writers(o.vehicles + 1, nullptr);
  for (unsigned id = 1; id <= o.vehicles; ++id) {
    VehicleEnds& e = fleet.add(id, [&, id](const Sample& s) {
      long long none = 0;
      if (t0_ns.load() == 0 && t0_ns.compare_exchange_strong(none, dds::monotonic_ns())) cpu0 = cpu_seconds();
      if (s.vehicle_id() != id) {
        ++foreign;
        return;
      }
      Sample copy = s;
      writers[id]->write(&copy);
      ++echoed;
    });
    writers[id] = e.writer;
  }
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const double wall = t0_ns.load() > 0 ? (dds::monotonic_ns() - t0_ns.load()) * 1e-9 : 0.0;
  std::printf("%s\n", nlohmann::json{{"role", "echo"}, {"mode", o.mode}, {"vehicles", o.vehicles},
                                     {"cpu_cores", wall > 0 ? (cpu_seconds() - cpu0.load()) / wall : 0.0}, {"echoed", echoed.load()},
                                     {"foreign_samples", foreign.load()}}.dump().c_str());
  return 0;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

/// Every vehicle's samples at 1 kHz on an absolute schedule; the round trip of each echo.
int drive(const Options& o) {
  Fleet fleet(o, "vf_ping", "vf_pong");
  std::mutex m;
  std::vector<double> trips;
  unsigned long long foreign = 0;
  std::vector<fdds::DataWriter*> writers;
  for (unsigned id = 1; id <= o.vehicles; ++id) {
    writers.push_back(fleet.add(id, [&, id](const Sample& s) {
      const long long now = dds::monotonic_ns();
      std::lock_guard<std::mutex> lock(m);
      if (s.vehicle_id() != id) ++foreign;
      else trips.push_back((now - s.stamp_ns()) * 1e-3);
    }).writer);
  }
  if (!fleet.matched(20.0)) {
    std::fprintf(stderr, "aftc-bench-vehicle-filter: the echo process did not match within 20 s\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const long long period_ns = 1000000;
  const unsigned long long steps = static_cast<unsigned long long>(o.seconds * 1000.0);
  const double cpu0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  Sample s;
  for (unsigned long long k = 0; k < steps && !g_stop; ++k) {
    next.tv_nsec += period_ns;
    if (next.tv_nsec >= 1000000000L) { next.tv_nsec -= 1000000000L; ++next.tv_sec; }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    for (unsigned id = 1; id <= o.vehicles; ++id) {
      s.vehicle_id(id);
      s.seq(k);
      s.stamp_ns(dds::monotonic_ns());
      writers[id - 1]->write(&s);
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the last echoes
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = (cpu_seconds() - cpu0) / wall;
  std::lock_guard<std::mutex> lock(m);
  const unsigned long long sent = steps * o.vehicles;
  std::printf("%s\n", nlohmann::json{{"role", "drive"}, {"mode", o.mode}, {"vehicles", o.vehicles}, {"cpu_cores", cpu},
                                     {"sent", sent}, {"without_echo", sent > trips.size() ? sent - trips.size() : 0},
                                     {"foreign_echoes", foreign}, {"round_trip_us", {{"p50", percentile(trips, 0.5)},
                                     {"p99", percentile(trips, 0.99)}, {"max", percentile(trips, 1.0)}}}}.dump().c_str());
  return 0;
}

}  // namespace
}  // namespace aftc::bench

int main(int argc, char** argv) {
  using aftc::bench::Options;
  Options o;
  CLI::App app{"aftc-bench-vehicle-filter: content filter, partitions or none for a fleet's vehicles, measured"};
  app.add_option("role", o.role, "echo | drive")->required()->check(CLI::IsMember({"echo", "drive"}));
  app.add_option("--mode", o.mode, "filter | partition | none")->check(CLI::IsMember({"filter", "partition", "none"}));
  app.add_option("--vehicles", o.vehicles, "vehicles")->check(CLI::Range(1u, 256u));
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--qos", o.qos_file, "QoS XML profiles (deploy/qos/aftc_qos.xml)")->required()->check(CLI::ExistingFile);
  app.add_option("--topic-prefix", o.topic_prefix, "topic name prefix");
  app.add_option("--seconds", o.seconds, "drive: seconds of samples")->check(CLI::Range(0.1, 3600.0));
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, [](int) { aftc::bench::g_stop = true; });
  std::signal(SIGTERM, [](int) { aftc::bench::g_stop = true; });
  try {
    return o.role == "echo" ? aftc::bench::echo(o) : aftc::bench::drive(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aftc-bench-vehicle-filter: %s\n", e.what());
    return 1;
  }
}
