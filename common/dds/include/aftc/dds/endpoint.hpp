// Typed DataWriter/DataReader wrappers. Listeners are attached to the endpoints themselves with
// an explicit status mask (NOTES.md: participant-level listeners crash on writer deadlines) and
// are noexcept. A reader either hands each received sample to a callback (tools: supervisor,
// dashboard, tests) or is polled (the nodes: its listener only wakes their runner, runner.hpp).
#pragma once

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <atomic>
#include <memory>
#include <functional>
#include <optional>
#include <type_traits>
#include <string>

#include "aftc/dds/participant.hpp"

namespace aftc::dds {

/// With DDS Security on, a refused endpoint is almost always one the permissions do not grant.
inline std::string refusal_hint(const Participant& p) {
  return p.security_subject().empty() ? std::string()
                                      : " (DDS Security: not granted by the permissions of " + p.security_subject() + ")";
}

struct EndpointInfo {
  std::string topic;
  std::string profile;
  double deadline_ms = 0;   ///< 0: none
  bool deadline_derived = false;
};

template <class T, class PubSubType>
class Writer final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  /// rate_hz > 0: periodic topic, deadline derived from it if the profile has none.
  /// `vehicle`: the vehicle whose samples it writes, in that vehicle's partition
  /// (Participant::publisher; its readers are there, or in every vehicle's); std::nullopt: the
  /// default partition, for a topic that belongs to no vehicle (benchmarks).
  Writer(Participant& p, const std::string& topic, const std::string& profile, double rate_hz,
         std::optional<unsigned> vehicle) {
    using namespace eprosima::fastdds::dds;
    auto* t = p.topic(topic, TypeSupport(new PubSubType()));
    DataWriterQos qos = p.writer_qos(profile);
    info_ = apply_deadline(qos.deadline(), rate_hz, topic, profile);
    publisher_ = p.publisher(vehicle);
    writer_ = publisher_->create_datawriter(
        t, qos, this, StatusMask::offered_deadline_missed() << StatusMask::publication_matched());
    if (!writer_) throw DdsError("cannot create a writer on '" + topic + "' with profile '" + profile + "'" + refusal_hint(p));
  }
  ~Writer() override {
    if (writer_) {
      writer_->set_listener(nullptr);
      publisher_->delete_datawriter(writer_);
    }
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  bool write(T& sample) noexcept { return writer_->write(&sample); }
  /// Writes only while a reader is matched (true otherwise): for a sample that has already
  /// reached the readers of its own process another way (local_topic.hpp). A reader that
  /// matches gets the samples written after its match (volatile durability, as for write).
  bool write_if_read(T& sample) noexcept { return matched_.load(std::memory_order_relaxed) <= 0 || write(sample); }
  /// Waits until every matched reader has acknowledged what was written (reliable topics), at
  /// most `timeout_s`. False on timeout. Before a process exits: its last samples delivered.
  bool wait_acknowledged(double timeout_s) noexcept {
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<long double>(timeout_s))) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  int matched() const noexcept { return matched_.load(); }
  unsigned long long deadline_missed() const noexcept { return deadline_missed_.load(); }
  const EndpointInfo& info() const noexcept { return info_; }
  eprosima::fastdds::dds::DataWriter* get() const noexcept { return writer_; }

  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) noexcept override {
    matched_ = s.current_count;
  }
  void on_offered_deadline_missed(eprosima::fastdds::dds::DataWriter*,
                                  const eprosima::fastdds::dds::OfferedDeadlineMissedStatus&) noexcept override {
    ++deadline_missed_;
  }

 private:
  static EndpointInfo apply_deadline(eprosima::fastdds::dds::DeadlineQosPolicy& d, double rate_hz,
                                     const std::string& topic, const std::string& profile) {
    EndpointInfo info{topic, profile, 0, false};
    if (d.period == eprosima::fastrtps::c_TimeInfinite && rate_hz > 0) {
      d.period = derived_deadline(rate_hz);
      info.deadline_derived = true;
    }
    if (d.period != eprosima::fastrtps::c_TimeInfinite) info.deadline_ms = d.period.to_ns() * 1e-6;
    return info;
  }
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::atomic<int> matched_{0};
  std::atomic<unsigned long long> deadline_missed_{0};
  EndpointInfo info_;
  template <class, class> friend class Reader;
};

/// Tag of a polled reader (Reader's constructor).
struct Polled {};

template <class T, class PubSubType>
class Reader final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  /// Receives each valid sample with its SampleInfo (publication handle = which writer sent it).
  using Callback = std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)>;

  /// `callback` takes (const T&) or (const T&, const SampleInfo&). `vehicle`: only that
  /// vehicle's samples (its partition, Participant::subscriber); std::nullopt: every vehicle's.
  template <class F>
  Reader(Participant& p, const std::string& topic, const std::string& profile, F&& callback, double rate_hz = 0,
         std::optional<unsigned> vehicle = std::nullopt)
      : callback_(adapt(std::forward<F>(callback))), participant_(&p) {
    using namespace eprosima::fastdds::dds;
    create(p, topic, profile, rate_hz,
           StatusMask::data_available() << StatusMask::requested_deadline_missed() << StatusMask::subscription_matched()
                                        << StatusMask::liveliness_changed(),
           vehicle);
  }
  /// A polled reader: its listener only counts matches and deadline misses and, when a sample
  /// arrives, triggers the guard condition given to wake_on_data (a runner's); the samples wait in
  /// the reader until its owner takes them (take). A guard rather than the reader's own status
  /// condition: the runner resets it before it takes, so a sample that arrives while it takes
  /// triggers it again (Fast DDS resets the data-available status inside take, which can swallow
  /// the wake-up of a sample arriving at that moment).
  /// `vehicle`: only that vehicle's samples (its partition); std::nullopt: every vehicle's.
  Reader(Polled, Participant& p, const std::string& topic, const std::string& profile, double rate_hz = 0,
         std::optional<unsigned> vehicle = std::nullopt)
      : participant_(&p), polled_(true) {
    using namespace eprosima::fastdds::dds;
    create(p, topic, profile, rate_hz,
           StatusMask::data_available() << StatusMask::requested_deadline_missed() << StatusMask::subscription_matched()
                                        << StatusMask::liveliness_changed(),
           vehicle);
  }
  ~Reader() override {
    if (reader_) {
      wake_.store(nullptr);
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
      if (matched_.load() == 0) participant_->count_unmatched_reader(-1);
    }
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  int matched() const noexcept { return matched_.load(); }
  unsigned long long deadline_missed() const noexcept { return deadline_missed_.load(); }
  unsigned long long received() const noexcept { return received_.load(); }
  const EndpointInfo& info() const noexcept { return info_; }

  void on_data_available(eprosima::fastdds::dds::DataReader* r) noexcept override {
    if (polled_) {  // a wake-up, nothing else
      if (auto* guard = wake_.load(std::memory_order_acquire)) guard->set_trigger_value(true);
      return;
    }
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (r->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++received_;
      handle(callback_, sample, info);
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) noexcept override {
    const int before = matched_.exchange(s.current_count);
    if (before == 0 && s.current_count > 0) participant_->count_unmatched_reader(-1);
    if (before > 0 && s.current_count == 0) participant_->count_unmatched_reader(+1);
  }
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) noexcept override {
    ++deadline_missed_;
  }
  unsigned long long callback_errors() const noexcept { return callback_errors_.load(); }

  /// Polled reader: takes every valid sample it holds, calling f(sample, info) for each, in the
  /// caller's thread. Returns how many. Allocates nothing once `scratch` has its size.
  template <class F>
  std::size_t take(F&& f, T& scratch) noexcept {
    eprosima::fastdds::dds::SampleInfo info;
    std::size_t n = 0;
    while (reader_->take_next_sample(&scratch, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++received_;
      ++n;
      handle(f, scratch, info);
    }
    return n;
  }
  /// Polled reader: `guard` is triggered when a sample arrives (null: none); it must outlive the
  /// reader or be reset to null first.
  void wake_on_data(eprosima::fastdds::dds::GuardCondition* guard) noexcept {
    wake_.store(guard, std::memory_order_release);
    if (guard && reader_->get_unread_count() > 0) guard->set_trigger_value(true);  // arrived before
  }

 private:
  /// Runs f(sample, info); a sample whose handling fails (e.g. no memory) is dropped, counted and reported.
  template <class F>
  void handle(F& f, const T& sample, const eprosima::fastdds::dds::SampleInfo& info) noexcept {
    try {
      f(sample, info);
    } catch (const std::exception& e) {
      ++callback_errors_;
      participant_->report_callback_error(e.what());
    } catch (...) {
      ++callback_errors_;
      participant_->report_callback_error("unknown exception");
    }
  }
  void create(Participant& p, const std::string& topic, const std::string& profile, double rate_hz,
              const eprosima::fastdds::dds::StatusMask& mask, std::optional<unsigned> vehicle = std::nullopt) {
    using namespace eprosima::fastdds::dds;
    TopicDescription* t = p.topic(topic, TypeSupport(new PubSubType()));
    DataReaderQos qos = p.reader_qos(profile);
    info_ = Writer<T, PubSubType>::apply_deadline(qos.deadline(), rate_hz, topic, profile);
    subscriber_ = p.subscriber(vehicle);
    reader_ = subscriber_->create_datareader(t, qos, this, mask);
    if (!reader_) throw DdsError("cannot create a reader on '" + topic + "' with profile '" + profile + "'" + refusal_hint(p));
    p.count_unmatched_reader(+1);
  }
  template <class F>
  static Callback adapt(F&& f) {
    if constexpr (std::is_invocable_v<F&, const T&, const eprosima::fastdds::dds::SampleInfo&>) {
      return Callback(std::forward<F>(f));
    } else {
      return [g = std::forward<F>(f)](const T& sample, const eprosima::fastdds::dds::SampleInfo&) mutable { g(sample); };
    }
  }
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  Callback callback_;
  Participant* participant_;
  bool polled_ = false;
  std::atomic<eprosima::fastdds::dds::GuardCondition*> wake_{nullptr};
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::atomic<int> matched_{0};
  std::atomic<unsigned long long> deadline_missed_{0};
  std::atomic<unsigned long long> received_{0};
  std::atomic<unsigned long long> callback_errors_{0};
  EndpointInfo info_;
};

}  // namespace aftc::dds
