// A content filter "this vehicle's samples only" for the aftc types (every one begins with its key
// `vehicle_id`, an unsigned long): it reads that first field of the serialized sample, so it needs
// no TypeObject (Fast DDS's SQL filter does, and generated TypeObjects make every sample's
// construction ~1000x slower: NOTES.md). Registered by every aftc participant under the filter
// class kVehicleFilterClass: a writer that knows a reader's filter evaluates it and does not send
// it the other vehicles' samples (writer-side filtering); a foreign writer's samples are filtered
// by the reader. aftc keeps vehicles apart by partitions (Participant::publisher(vehicle)); this
// filter is the alternative bench/bench_vehicle_filter.cpp measures against them.
#pragma once

#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>

namespace aftc::dds {

inline constexpr const char* kVehicleFilterClass = "AFTC_VEHICLE";

/// Accepts the samples whose vehicle_id is the filter's one parameter (a decimal number).
class VehicleFilterFactory final : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char* filter_class_name, const char* type_name,
                                     const eprosima::fastdds::dds::TopicDataType* data_type, const char* filter_expression,
                                     const ParameterSeq& filter_parameters,
                                     eprosima::fastdds::dds::IContentFilter*& filter_instance) override;
  ReturnCode_t delete_content_filter(const char* filter_class_name,
                                     eprosima::fastdds::dds::IContentFilter* filter_instance) override;
};

/// The vehicle_id of a serialized aftc sample (CDR, either byte order); false if it is too short.
bool serialized_vehicle_id(const eprosima::fastrtps::rtps::SerializedPayload_t& payload, unsigned& vehicle_id) noexcept;

}  // namespace aftc::dds
