// Hand-over of a loop topic between nodes driven by one runner (runner.hpp): a message written
// by one node of the process is given to the others that read it, in the writing thread, as a
// call that stores it in their inbox (they act on it at their next poll). It is also written on
// DDS while a reader outside the process is matched (dashboard, monitors, other hosts;
// publish_loop_message). A node whose
// input topic comes this way has no DDS reader on it: it takes that topic from its own process
// only (a second controller on the domain is then never heard by a composed plant).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "aftc/dds/endpoint.hpp"
#include "aftc/dds/topics.hpp"

namespace aftc::app {

template <class T>
class LocalTopic {
 public:
  /// `sink(message, now_ns)`: stores the message (never steps, never writes).
  using Sink = std::function<void(const T&, long long)>;
  void subscribe(Sink sink) { sinks_.push_back(std::move(sink)); }
  bool has_readers() const noexcept { return !sinks_.empty(); }
  std::size_t readers() const noexcept { return sinks_.size(); }
  void deliver(const T& m, long long now_ns) const {
    for (const auto& s : sinks_) s(m, now_ns);
  }

 private:
  std::vector<Sink> sinks_;
};

/// The loop topics handed over within a process (null: over DDS). A node given a topic it
/// writes delivers there too; given a topic it reads, it reads it only there.
struct LocalLinks {
  LocalTopic<aftc_msgs::SensorSample>* sensor = nullptr;
  LocalTopic<aftc_msgs::ForceCommand>* command = nullptr;
  LocalTopic<aftc_msgs::FaultEstimate>* estimate = nullptr;
};

/// Publishes loop message `m` (stamped: its stamp_ns is the hand-over's time): to the nodes of
/// this process that read it when its topic is handed over here (`local`), and on DDS: always
/// when it is not handed over (`local` null); when it is, only while a reader outside the
/// process is matched (Writer::write_if_read): an unread write costs the write path and a
/// wake-up of Fast DDS's event thread (its deadline timer) every period.
template <class Writer, class T>
void publish_loop_message(Writer& writer, const LocalTopic<T>* local, T& m) {
  if (local) {
    writer.write_if_read(m);
    local->deliver(m, m.stamp_ns());
  } else {
    writer.write(m);
  }
}

/// A node's loop input `topic` for vehicle `vehicle_id`: handed over by `local` when given (then
/// `sink(message, now_ns)` stores what arrives, and there is no reader: null is returned), else a
/// polled DDS reader of that vehicle's samples only (its partition) with the profile
/// periodic_reader at the loop rate.
template <class T, class PubSubType, class Sink>
std::unique_ptr<dds::Reader<T, PubSubType>> loop_input(LocalTopic<T>* local, dds::Participant& p, const std::string& topic,
                                                       double rate_hz, unsigned vehicle_id, Sink sink) {
  if (local) {
    local->subscribe(std::move(sink));
    return nullptr;
  }
  return std::make_unique<dds::Reader<T, PubSubType>>(dds::Polled{}, p, topic, "periodic_reader", rate_hz, vehicle_id);
}

}  // namespace aftc::app
