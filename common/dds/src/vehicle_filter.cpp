#include "aftc/dds/vehicle_filter.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdlib>
#include <string>

namespace aftc::dds {

namespace {
class VehicleFilter final : public eprosima::fastdds::dds::IContentFilter {
 public:
  explicit VehicleFilter(unsigned vehicle_id) : vehicle_id_(vehicle_id) {}
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    unsigned v = 0;
    return serialized_vehicle_id(payload, v) && v == vehicle_id_;
  }
  unsigned vehicle_id_;
};
}  // namespace

bool serialized_vehicle_id(const eprosima::fastrtps::rtps::SerializedPayload_t& payload, unsigned& vehicle_id) noexcept {
  // 4 bytes of encapsulation (byte 1: 1 little endian, 0 big endian), then the first field.
  if (payload.data == nullptr || payload.length < 8) return false;
  const unsigned char* d = payload.data;
  const bool little = (d[1] & 1) != 0;
  vehicle_id = little ? (d[4] | d[5] << 8 | d[6] << 16 | static_cast<unsigned>(d[7]) << 24)
                      : (d[7] | d[6] << 8 | d[5] << 16 | static_cast<unsigned>(d[4]) << 24);
  return true;
}

VehicleFilterFactory::ReturnCode_t VehicleFilterFactory::create_content_filter(
    const char*, const char*, const eprosima::fastdds::dds::TopicDataType*, const char*, const ParameterSeq& filter_parameters,
    eprosima::fastdds::dds::IContentFilter*& filter_instance) {
  if (filter_parameters.length() != 1 || filter_parameters[0] == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  char* end = nullptr;
  const unsigned long v = std::strtoul(filter_parameters[0], &end, 10);
  if (end == filter_parameters[0] || *end != '\0') return ReturnCode_t::RETCODE_BAD_PARAMETER;
  delete static_cast<VehicleFilter*>(filter_instance);  // an update replaces it
  filter_instance = new VehicleFilter(static_cast<unsigned>(v));
  return ReturnCode_t::RETCODE_OK;
}

VehicleFilterFactory::ReturnCode_t VehicleFilterFactory::delete_content_filter(const char*,
                                                                               eprosima::fastdds::dds::IContentFilter* filter_instance) {
  delete static_cast<VehicleFilter*>(filter_instance);
  return ReturnCode_t::RETCODE_OK;
}

}  // namespace aftc::dds
