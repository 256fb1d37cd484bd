#include "aftc/dds/participant.hpp"

#include "aftc/dds/security.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <time.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <mutex>

namespace aftc::dds {

using namespace eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

namespace {
// Fast DDS logs to stdout by default; its warnings and errors (DDS Security prints some at
// shutdown) would then corrupt what a process prints there, e.g. `aftc-supervisor status --json`.
void fastdds_log_to_stderr() {
  static std::once_flag once;
  std::call_once(once, [] {
    Log::ClearConsumers();
    Log::RegisterConsumer(std::make_unique<StdoutErrConsumer>());
  });
}
}  // namespace

Participant::Participant(const ParticipantOptions& o) : options_(o) {
  fastdds_log_to_stderr();
  auto* factory = DomainParticipantFactory::get_instance();
  std::error_code ec;
  if (o.qos_file.empty() || !std::filesystem::is_regular_file(o.qos_file, ec)) {
    throw DdsError("QoS profiles file not found: '" + o.qos_file + "'");
  }
  if (factory->load_XML_profiles_file(o.qos_file) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(o.qos_file + ": the QoS XML profiles do not load (malformed XML or unknown element)");
  }
  DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(o.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(o.qos_file + ": no participant profile '" + o.participant_profile + "'");
  }
  qos.name(o.name);
  on_callback_error_ = o.on_callback_error;
  if (!o.security_dir.empty()) {
    // The deliberate exception to "QoS from XML only": the builtin security plugins, from the
    // files of --security DIR (checked first, since Fast DDS does not say why it refuses them).
    const SecurityFiles files = security_files(o.security_dir, o.security_identity);
    security_subject_ = validate_security_files(files);
    const auto policy = security_properties(files);
    for (const auto& property : policy.properties()) qos.properties().properties().push_back(property);
  }
  participant_ = factory->create_participant(o.domain_id, qos);
  if (!participant_) {
    throw DdsError("cannot create a DDS participant in domain " + std::to_string(o.domain_id) +
                   " with profile '" + o.participant_profile + "'" +
                   (o.security_dir.empty() ? "" : " and the security files of '" + o.security_identity + "' in " + o.security_dir));
  }
  if (participant_->register_content_filter_factory(kVehicleFilterClass, &vehicle_filters_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register the vehicle content filter");
  }
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create DDS publisher/subscriber");
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

Topic* Participant::topic(const std::string& name, TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string full = options_.topic_prefix + "/" + name;
  auto it = topics_.find(full);
  if (it != topics_.end()) return it->second;
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    // Already registered (several topics of one type) is fine; anything else shows at create_topic.
  }
  Topic* t = participant_->create_topic(full, type.get_type_name(), TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create topic '" + full + "'");
  topics_[full] = t;
  return t;
}

std::string vehicle_partition(unsigned vehicle_id) { return "vehicle_" + std::to_string(vehicle_id); }

Publisher* Participant::publisher(std::optional<unsigned> vehicle) {
  if (!vehicle) return publisher_;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = vehicle_publishers_.find(*vehicle);
  if (it != vehicle_publishers_.end()) return it->second;
  PublisherQos qos = PUBLISHER_QOS_DEFAULT;
  qos.partition().push_back(vehicle_partition(*vehicle).c_str());
  Publisher* pub = participant_->create_publisher(qos);
  if (!pub) throw DdsError("cannot create the publisher of partition " + vehicle_partition(*vehicle));
  vehicle_publishers_[*vehicle] = pub;
  return pub;
}

Subscriber* Participant::subscriber(std::optional<unsigned> vehicle) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = vehicle_subscribers_.find(vehicle);
  if (it != vehicle_subscribers_.end()) return it->second;
  const std::string partition = vehicle ? vehicle_partition(*vehicle) : std::string(kEveryVehiclePartition);
  SubscriberQos qos = SUBSCRIBER_QOS_DEFAULT;
  qos.partition().push_back(partition.c_str());
  Subscriber* sub = participant_->create_subscriber(qos);
  if (!sub) throw DdsError("cannot create the subscriber of partition " + partition);
  vehicle_subscribers_[vehicle] = sub;
  return sub;
}

TopicDescription* Participant::vehicle_topic(const std::string& name, TypeSupport type, unsigned vehicle_id) {
  Topic* related = topic(name, type);
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string full = options_.topic_prefix + "/" + name + "/vehicle_" + std::to_string(vehicle_id);
  auto it = filtered_.find(full);
  if (it != filtered_.end()) return it->second;
  ContentFilteredTopic* f = participant_->create_contentfilteredtopic(full, related, "vehicle_id = %0",
                                                                     {std::to_string(vehicle_id)}, kVehicleFilterClass);
  if (!f) throw DdsError("cannot create the filtered topic '" + full + "'");
  filtered_[full] = f;
  return f;
}

DataWriterQos Participant::writer_qos(const std::string& profile) const {
  DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(options_.qos_file + ": no data_writer profile '" + profile + "'");
  }
  return qos;
}

DataReaderQos Participant::reader_qos(const std::string& profile) const {
  DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(options_.qos_file + ": no data_reader profile '" + profile + "'");
  }
  return qos;
}

eprosima::fastrtps::Duration_t derived_deadline(double rate_hz) {
  const double seconds = std::max(3e-3, 3.0 / rate_hz);
  const auto ns = static_cast<long long>(seconds * 1e9);
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1000000000LL),
                                        static_cast<uint32_t>(ns % 1000000000LL));
}

long long monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

std::string host_name() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace aftc::dds
