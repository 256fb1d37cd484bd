// Publishes a component's ComponentHealth at a fixed wall-clock rate (10 Hz by default). The
// caller fills the message's fields; host, pid, security subject and component name are set here.
#pragma once

#include <unistd.h>

#include "aftc/dds/endpoint.hpp"
#include "aftc/dds/topics.hpp"

namespace aftc::dds {

class HealthPublisher {
 public:
  HealthPublisher(Participant& p, unsigned vehicle_id, const std::string& component, double rate_hz = 10.0)
      : participant_(&p), writer_(p, topic::kHealth, "health_writer", 0, vehicle_id), period_ns_(static_cast<long long>(1e9 / rate_hz)) {
    msg_.vehicle_id(vehicle_id);
    msg_.component_name(component);
    msg_.host(host_name());
    msg_.pid(static_cast<int32_t>(getpid()));
    msg_.security_subject(clip(p.security_subject(), text::kSecuritySubject));
  }
  aftc_msgs::ComponentHealth& message() noexcept { return msg_; }
  /// True when a health message is due (the caller then fills it and calls publish()).
  bool due() const noexcept { return monotonic_ns() - last_ns_ >= period_ns_; }
  /// When the next message is due (CLOCK_MONOTONIC ns): a runner's wake-up time.
  long long next_due_ns() const noexcept { return last_ns_ + period_ns_; }
  void publish() noexcept {
    last_ns_ = monotonic_ns();
    msg_.unmatched_readers(static_cast<uint32_t>(participant_->unmatched_readers()));
    msg_.callback_errors(participant_->callback_errors());
    writer_.write(msg_);
  }
  /// State and detail (cut to text::kHealthDetail characters) of the next message.
  void set_state(HealthState s, const std::string& detail) {
    msg_.state(static_cast<unsigned char>(s));
    msg_.detail(clip(detail, text::kHealthDetail));
  }
  void publish_state(HealthState s, const std::string& detail) {
    set_state(s, detail);
    publish();
  }

 private:
  Participant* participant_;
  Writer<aftc_msgs::ComponentHealth, aftc_msgs::ComponentHealthPubSubType> writer_;
  aftc_msgs::ComponentHealth msg_;
  long long period_ns_;
  long long last_ns_ = 0;
};

}  // namespace aftc::dds
