// aftc-bench-ping: the DDS floor under the loop. A SensorSample-sized message goes out on
// "<prefix>/ping" and is echoed back on "<prefix>/pong" with aftc's own participant profile,
// transport and the loop topics' QoS profiles (periodic_writer / periodic_reader of the XML file),
// so a lockstep step or a real-time round trip can be read as a multiple of this floor.
//
//   aftc-bench-ping pong [common options]                    echo until SIGINT/SIGTERM
//   aftc-bench-ping ping [common options] [--count N] [--pace HZ] [--label TEXT]
//   aftc-bench-ping inprocess [common options] [--count N] [--pace HZ] [--label TEXT]
//
// ping/inprocess print one line "floor LABEL: N round trips, p50 .. us, p99 .. us, p99.9 .. us,
// max .. us, lost L" (with --json, one JSON object instead). --pace 0 is flat out (the next ping
// leaves as soon as the echo is back); otherwise pings leave on an absolute 1/HZ schedule.
// inprocess: echo and ping are in this process over one participant (Fast DDS's intra-process
// delivery, as the XML profile's library settings give it). A ping without its echo within 1 s is
// counted lost. Both ends derive the topics' deadlines from --rate as the components do (default
// 1000 Hz; give the same --rate to both). Not a test: figures, see bench/RESULTS.md.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <ctime>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "../components/common/process.hpp"
#include "../components/common/runner.hpp"
#include "aftc/dds/endpoint.hpp"
#include "aftc/dds/topics.hpp"

namespace aftc::bench {
namespace {

using SampleWriter = dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType>;
using SampleReader = dds::Reader<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType>;
constexpr const char* kWriterProfile = "periodic_writer";
constexpr const char* kReaderProfile = "periodic_reader";
constexpr unsigned kVehicle = 1;  ///< the endpoints are one vehicle's (its partition), as the loop's are

/// Echoes every ping back, from the reader's listener thread.
class Echo {
 public:
  Echo(dds::Participant& p, double rate_hz)
      : writer_(p, "pong", kWriterProfile, rate_hz, kVehicle),
        reader_(p, "ping", kReaderProfile, [this](const aftc_msgs::SensorSample& s) {
          aftc_msgs::SensorSample copy = s;
          writer_.write(copy);
        }, rate_hz, kVehicle) {}
  bool matched() const noexcept { return writer_.matched() > 0 && reader_.matched() > 0; }

 private:
  SampleWriter writer_;
  SampleReader reader_;
};

struct Figures {
  std::vector<double> round_trip_us;
  unsigned long long lost = 0;
};

/// Sends pings and waits for each echo (matching by seq).
class Pinger {
 public:
  Pinger(dds::Participant& p, double rate_hz)
      : writer_(p, "ping", kWriterProfile, rate_hz, kVehicle),
        reader_(p, "pong", kReaderProfile, [this](const aftc_msgs::SensorSample& s) {
          std::lock_guard<std::mutex> lock(mutex_);
          last_echo_seq_ = s.seq();
          last_echo_ns_ = dds::monotonic_ns();
          cv_.notify_all();
        }, rate_hz, kVehicle) {}

  bool matched() const noexcept { return writer_.matched() > 0 && reader_.matched() > 0; }

  /// One round trip [us], or a negative value when the echo did not come within 1 s.
  double round_trip(unsigned long long seq) {
    aftc_msgs::SensorSample sample;
    sample.vehicle_id(1);
    sample.seq(seq);
    const long long sent_ns = dds::monotonic_ns();
    sample.stamp_ns(sent_ns);
    writer_.write(sample);
    std::unique_lock<std::mutex> lock(mutex_);
    const bool back = cv_.wait_for(lock, std::chrono::seconds(1), [&] { return last_echo_seq_ == seq; });
    return back ? (last_echo_ns_ - sent_ns) * 1e-3 : -1.0;
  }

 private:
  SampleWriter writer_;
  SampleReader reader_;
  std::mutex mutex_;
  std::condition_variable cv_;
  unsigned long long last_echo_seq_ = 0;
  long long last_echo_ns_ = 0;
};

bool wait_until(const std::function<bool()>& done, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (app::stop_requested() || std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

void sleep_until_ns(long long t_ns) {
  timespec ts{static_cast<time_t>(t_ns / 1000000000LL), static_cast<long>(t_ns % 1000000000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    if (app::stop_requested()) return;
  }
}

/// Warm-up (discovery settled, caches hot), then `count` timed round trips.
Figures measure(Pinger& pinger, unsigned long long count, double rate_hz) {
  Figures f;
  f.round_trip_us.reserve(count);
  const unsigned long long warmup = 200;
  const long long period_ns = rate_hz > 0 ? static_cast<long long>(std::llround(1e9 / rate_hz)) : 0;
  long long next_ns = dds::monotonic_ns();
  for (unsigned long long k = 1; k <= warmup + count && !app::stop_requested(); ++k) {
    if (period_ns > 0) {
      next_ns += period_ns;
      sleep_until_ns(next_ns);
    }
    const double rt = pinger.round_trip(k);
    if (k <= warmup) continue;
    if (rt < 0) {
      ++f.lost;
    } else {
      f.round_trip_us.push_back(rt);
    }
  }
  return f;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

void print(const Figures& f, const std::string& label, bool as_json) {
  const auto& v = f.round_trip_us;
  const double p50 = percentile(v, 0.5), p99 = percentile(v, 0.99), p999 = percentile(v, 0.999),
               max = v.empty() ? 0 : *std::max_element(v.begin(), v.end());
  if (as_json) {
    nlohmann::json j = {{"label", label}, {"round_trips", v.size()}, {"lost", f.lost},
                        {"p50_us", p50},  {"p99_us", p99},          {"p999_us", p999}, {"max_us", max}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("floor %s: %zu round trips, p50 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.0f us, lost %llu\n",
                label.c_str(), v.size(), p50, p99, p999, max, f.lost);
  }
  std::fflush(stdout);
}

}  // namespace

int ping_main(int argc, char** argv) {
  CLI::App cli{"aftc-bench-ping: round trip of a sample-sized message with aftc's QoS and transport"};
  app::CommonOptions common;
  std::string mode;
  unsigned long long count = 10000;
  double rate_hz = 0;
  std::string label;
  bool as_json = false;
  double wait_s = 30;
  cli.add_option("mode", mode, "pong (echo) | ping (against a pong process) | inprocess (both here)")
      ->required()
      ->check(CLI::IsMember({"pong", "ping", "inprocess"}));
  app::add_common_options(cli, common);
  cli.add_option("--count", count, "timed round trips (after 200 of warm-up)")->check(CLI::Range(1ull, 10000000ull));
  cli.add_option("--pace", rate_hz, "pings per second on an absolute schedule (0: flat out)")
      ->check(CLI::Range(0.0, 100000.0));
  cli.add_option("--label", label, "name printed with the figures (default: the mode and pace)");
  cli.add_flag("--json", as_json, "print one JSON object");
  cli.add_option("--wait", wait_s, "how long to wait for the echo to match [s]")->check(CLI::Range(0.1, 600.0));
  if (const int rc = app::parse(cli, argc, argv); rc >= 0) return rc;
  app::setup_logging("bench-ping", common.log_level);
  app::install_signal_handlers();
  app::apply_thread_priority(common.rt_priority);
  if (label.empty()) label = mode + (rate_hz > 0 ? " paced " + std::to_string(static_cast<int>(rate_hz)) + " Hz" : " flat out");
  return app::run_guarded([&] {
    dds::Participant participant(app::participant_options(common, "bench_" + mode));
    // The loop topics' deadlines as the components derive them: from the loop rate (--rate).
    const double deadline_rate = app::loop_rate_hz(common, nullptr);
    if (mode == "pong") {
      Echo echo(participant, deadline_rate);
      while (!app::stop_requested()) app::sleep_unless_stopped(0.1);
      return 0;
    }
    std::unique_ptr<Echo> local_echo;
    if (mode == "inprocess") local_echo = std::make_unique<Echo>(participant, deadline_rate);
    Pinger pinger(participant, deadline_rate);
    if (!wait_until([&] { return pinger.matched() && (!local_echo || local_echo->matched()); }, wait_s)) {
      spdlog::error("no echo matched within {} s on domain {} (is `aftc-bench-ping pong` running?)", wait_s,
                    common.domain);
      return 1;
    }
    const Figures f = measure(pinger, count, rate_hz);
    print(f, label, as_json);
    return f.round_trip_us.empty() ? 1 : 0;
  });
}

}  // namespace aftc::bench

int main(int argc, char** argv) { return aftc::bench::ping_main(argc, argv); }
