// Thin DDS layer (Fast DDS 2.9.1): one DomainParticipant per process, created from the XML QoS
// profiles in deploy/qos/ (the code never silently overrides them), topic names with a prefix
// (tests use unique ones), and typed writers/readers with counted deadline misses.
#pragma once

#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <atomic>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "aftc/config/config_error.hpp"
#include "aftc/dds/vehicle_filter.hpp"

namespace aftc::dds {

struct ParticipantOptions {
  int domain_id = 0;
  std::string qos_file;                 ///< XML profiles file (deploy/qos/aftc_qos.xml)
  std::string participant_profile = "aftc_participant";
  std::string name = "aftc";            ///< participant name (component)
  std::string topic_prefix = "aftc";    ///< topics are "<prefix>/<name>"
  /// Non-empty: DDS Security from this directory (security.hpp), with the identity (certificate,
  /// key, permissions) of `security_identity`. The plugin properties are added to the profile's.
  std::string security_dir;
  std::string security_identity;
  /// Called (from the listener thread) when a reader's callback threw: the sample is dropped,
  /// counted (Participant::callback_errors) and reported through this, e.g. to a log. Must not
  /// throw (it is called inside noexcept listeners; an exception from it is swallowed).
  std::function<void(const char* what)> on_callback_error;
};

/// Raised when DDS entities cannot be created (bad profile, bad domain, ...).
class DdsError : public aftc::Error {
 public:
  using aftc::Error::Error;
};

class Participant {
 public:
  /// Loads the XML file (throws DdsError naming the file if it does not load), creates the
  /// participant from the profile with the given domain id, and a publisher and a subscriber.
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const noexcept { return participant_; }
  /// The default publisher and subscriber (no partition): for topics that belong to no vehicle.
  eprosima::fastdds::dds::Publisher* publisher() const noexcept { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const noexcept { return subscriber_; }
  /// The publisher of a vehicle's writers: in the partition "vehicle_<id>" (vehicle_partition),
  /// created once. Without a vehicle, the default publisher. Throws DdsError if it cannot be made.
  eprosima::fastdds::dds::Publisher* publisher(std::optional<unsigned> vehicle);
  /// The subscriber of a vehicle's readers (partition "vehicle_<id>"), or without a vehicle the
  /// one of readers that hear every vehicle (partition "vehicle_*"); created once. Throws DdsError.
  eprosima::fastdds::dds::Subscriber* subscriber(std::optional<unsigned> vehicle);
  const ParticipantOptions& options() const noexcept { return options_; }
  /// How many of its DataReaders (made by dds::Reader) have no matched writer.
  int unmatched_readers() const noexcept { return unmatched_readers_.load(); }
  /// Bookkeeping of dds::Reader: +1 when a reader is made or loses its last writer, -1 when it
  /// gets its first writer or is deleted without one (the order of the calls does not matter).
  void count_unmatched_reader(int delta) noexcept { unmatched_readers_ += delta; }
  /// Bookkeeping of dds::Reader: a callback threw `what` and its sample was dropped.
  void report_callback_error(const char* what) noexcept {
    ++callback_errors_;
    if (!on_callback_error_) return;
    try {
      on_callback_error_(what);
    } catch (...) {
    }
  }
  /// Samples dropped because a reader's callback threw (all readers of this participant).
  unsigned long long callback_errors() const noexcept { return callback_errors_.load(); }
  /// The certificate subject when secured, else empty.
  const std::string& security_subject() const noexcept { return security_subject_; }

  /// The topic "<prefix>/<name>" of the given type, created once and shared.
  eprosima::fastdds::dds::Topic* topic(const std::string& name, eprosima::fastdds::dds::TypeSupport type);
  /// That topic seen through the filter "vehicle_id = <vehicle_id>" (a content-filtered topic,
  /// created once): a reader on it gets only that vehicle's samples, filtered by the writer where
  /// Fast DDS can (a writer that knows the reader's filter does not send it the others).
  eprosima::fastdds::dds::TopicDescription* vehicle_topic(const std::string& name, eprosima::fastdds::dds::TypeSupport type,
                                                          unsigned vehicle_id);

  /// QoS of a data_writer / data_reader profile of the XML file; throws DdsError if unknown.
  eprosima::fastdds::dds::DataWriterQos writer_qos(const std::string& profile) const;
  eprosima::fastdds::dds::DataReaderQos reader_qos(const std::string& profile) const;

 private:
  ParticipantOptions options_;
  std::string security_subject_;
  std::atomic<int> unmatched_readers_{0};
  std::atomic<unsigned long long> callback_errors_{0};
  std::function<void(const char*)> on_callback_error_;
  VehicleFilterFactory vehicle_filters_;  ///< registered with the participant; outlives it
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::map<std::string, eprosima::fastdds::dds::TopicDescription*> filtered_;
  std::map<unsigned, eprosima::fastdds::dds::Publisher*> vehicle_publishers_;
  std::map<std::optional<unsigned>, eprosima::fastdds::dds::Subscriber*> vehicle_subscribers_;
};

/// The partition of a vehicle's endpoints: "vehicle_<id>". Every endpoint of a vehicle (its
/// loop, health, commands and truth) is in it; a reader of every vehicle is in "vehicle_*".
std::string vehicle_partition(unsigned vehicle_id);
/// The partition pattern of readers of every vehicle.
inline constexpr const char* kEveryVehiclePartition = "vehicle_*";

/// Deadline for a periodic topic at a loop rate, used only when the XML profile leaves the
/// deadline infinite: 3 periods, and at least 3 ms (2.9.1 rounds the deadline timer down to
/// whole milliseconds and fires ~1 ms early; NOTES.md).
eprosima::fastrtps::Duration_t derived_deadline(double rate_hz);

/// Wall-clock now (CLOCK_MONOTONIC) in nanoseconds.
long long monotonic_ns() noexcept;

/// Fills the host name and process id for health messages.
std::string host_name();

}  // namespace aftc::dds
