// Test tool: an intruder on a (secured) aftc domain, with the certificates of a given identity
// or none. It tries one thing and says by its exit status whether it got through:
//   aftc-test-rogue read-sensor  DOMAIN PREFIX QOS SECONDS [SECURITY_DIR IDENTITY]
//       0: it read sensor samples (prints how many), 10: none within SECONDS
//   inject-fault=ID              DOMAIN PREFIX QOS SECONDS [SECURITY_DIR IDENTITY]
//       0: a fault command ID was written to matched plant reader(s) (prints how many),
//       10: written but no reader matched within SECONDS, 11: access control refused the writer
//   run-control=DURATION_S,RATE_HZ DOMAIN PREFIX QOS SECONDS
//       0: a Prepare for run 99 with that duration and rate was written to matched reader(s)
//       (e.g. an impossible one: the components must refuse it, not crash), 10: none matched
//   2: bad usage, or its participant was refused (the message says why)
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "aftc/dds/endpoint.hpp"
#include "aftc/dds/topics.hpp"

namespace aftc {
namespace {

bool wait_for(double seconds, const std::function<bool()>& done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

int read_sensor(dds::Participant& p, double seconds) {
  std::atomic<int> seen{0};
  dds::Reader<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> reader(
      p, dds::topic::kSensor, "periodic_reader", [&](const aftc_msgs::SensorSample&) { ++seen; });
  if (!wait_for(seconds, [&] { return seen.load() >= 10; })) {
    std::printf("rogue: read %d sensor samples in %.1f s (matched writers %d)\n", seen.load(), seconds, reader.matched());
    return seen.load() > 0 ? 0 : 10;
  }
  std::printf("rogue: read %d sensor samples\n", seen.load());
  return 0;
}

int inject_fault(dds::Participant& p, const std::string& id, double seconds) {
  using FaultWriter = dds::Writer<aftc_msgs::FaultCommand, aftc_msgs::FaultCommandPubSubType>;
  std::unique_ptr<FaultWriter> writer;
  try {
    writer = std::make_unique<FaultWriter>(p, dds::topic::kFaultCommand, "fault_command_writer", 0, 1);
  } catch (const dds::DdsError& e) {
    std::printf("rogue: fault command writer refused by access control: %s\n", e.what());
    return 11;
  }
  const bool matched = wait_for(seconds, [&] { return writer->matched() > 0; });
  aftc_msgs::FaultCommand c;
  c.vehicle_id(1);
  c.id(id);
  c.actuator(2);
  c.kind(1);  // offset
  c.value(500.0);
  c.at_time_s(-1.0);
  writer->write(c);
  if (!writer->wait_acknowledged(seconds)) std::printf("rogue: the fault command was not acknowledged within %.1f s\n", seconds);
  std::printf("rogue: fault command '%s' written, %d reader(s) matched\n", id.c_str(), writer->matched());
  return matched ? 0 : 10;
}

int send_run_control(dds::Participant& p, const std::string& spec, double seconds) {
  const auto comma = spec.find(',');
  if (comma == std::string::npos) {
    std::fprintf(stderr, "rogue: run-control=DURATION_S,RATE_HZ expected, got '%s'\n", spec.c_str());
    return 2;
  }
  dds::Writer<aftc_msgs::RunControl, aftc_msgs::RunControlPubSubType> writer(p, dds::topic::kRunControl,
                                                                            "state_command_writer", 0, 1);
  const bool matched = wait_for(seconds, [&] { return writer.matched() >= 3; });
  aftc_msgs::RunControl c;
  c.vehicle_id(1);
  c.run_id(99);
  c.action(static_cast<unsigned char>(dds::RunAction::Prepare));
  c.duration_s(std::strtod(spec.substr(0, comma).c_str(), nullptr));  // "inf" and "nan" parse
  c.rate_hz(std::strtod(spec.substr(comma + 1).c_str(), nullptr));
  c.case_name("rogue");
  writer.write(c);
  if (!writer.wait_acknowledged(seconds)) std::printf("rogue: the run control was not acknowledged within %.1f s\n", seconds);
  std::printf("rogue: run control (duration %g s, rate %g Hz) written, %d reader(s) matched\n", c.duration_s(),
              c.rate_hz(), writer.matched());
  return matched ? 0 : 10;
}

}  // namespace

int rogue_main(int argc, char** argv) {
  if (argc != 6 && argc != 8) {
    std::fprintf(stderr, "usage: %s read-sensor|inject-fault[=ID]|run-control=DURATION_S,RATE_HZ DOMAIN PREFIX QOS SECONDS [SECURITY_DIR IDENTITY]\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  dds::ParticipantOptions o;
  o.domain_id = std::atoi(argv[2]);
  o.topic_prefix = argv[3];
  o.qos_file = argv[4];
  const double seconds = std::atof(argv[5]);
  o.name = "rogue";
  if (argc == 8) {
    o.security_dir = argv[6];
    o.security_identity = argv[7];
  }
  try {
    dds::Participant p(o);
    if (mode == "read-sensor") return read_sensor(p, seconds);
    if (mode.rfind("inject-fault=", 0) == 0) return inject_fault(p, mode.substr(13), seconds);
    if (mode.rfind("run-control=", 0) == 0) return send_run_control(p, mode.substr(12), seconds);
    std::fprintf(stderr, "rogue: unknown mode '%s'\n", mode.c_str());
    return 2;
  } catch (const dds::DdsError& e) {
    std::fprintf(stderr, "rogue: %s\n", e.what());
    return 2;
  }
}
}  // namespace aftc

int main(int argc, char** argv) { return aftc::rogue_main(argc, argv); }
