// Topic names, health states and the text limits of the string fields (conversions: convert.hpp).
//
//   topic            type             writer       readers                       QoS profile
//   sensor           SensorSample     plant        controller, observer          periodic
//   truth_batch      PlantTruthBatch  plant        supervisor, dashboard         truth_batch
//   command          ForceCommand     controller   plant, observer, supervisor   periodic
//   estimate         FaultEstimate    observer     controller, supervisor        periodic
//   fault_command    FaultCommand     supervisor   plant                         fault_command
//   mode_command     ModeCommand      supervisor   controller                    state_command
//   run_control      RunControl       supervisor   plant, observer, controller   state_command
//   health           ComponentHealth  everyone     supervisor (and peers)        health
#pragma once

#include <cstddef>
#include <string>

#include "aftc/dds/run_control.hpp"
#include "aftcPubSubTypes.h"

namespace aftc::dds {

namespace topic {
inline const std::string kSensor = "sensor";
inline const std::string kTruthBatch = "truth_batch";
inline const std::string kCommand = "command";
inline const std::string kEstimate = "estimate";
inline const std::string kFaultCommand = "fault_command";
inline const std::string kModeCommand = "mode_command";
inline const std::string kRunControl = "run_control";
inline const std::string kHealth = "health";
}  // namespace topic

enum class HealthState : unsigned char { Starting = 0, Ready = 1, Running = 2, Degraded = 3, Stopping = 4, Failed = 5 };
const char* to_string(HealthState s);

/// How many characters the code puts into the bounded string fields, from the bounds in
/// idl/aftc.idl (aftc_msgs::ID_MAX_LEN, ...; topics.cpp checks them against the generated
/// types). The health's detail and reason texts are cut one character below their bound.
namespace text {
constexpr std::size_t kId = aftc_msgs::ID_MAX_LEN;
constexpr std::size_t kSecuritySubject = aftc_msgs::SECURITY_SUBJECT_MAX_LEN;
constexpr std::size_t kHealthDetail = aftc_msgs::DETAIL_MAX_LEN - 1;
constexpr std::size_t kFaultReason = aftc_msgs::FAULT_REASON_MAX_LEN - 1;
constexpr std::size_t kRefusalReason = aftc_msgs::REFUSAL_REASON_MAX_LEN - 1;
constexpr std::size_t kTruthBatch = aftc_msgs::TRUTH_BATCH_MAX_LEN;  ///< truths a PlantTruthBatch holds
}  // namespace text

/// The first `max_chars` characters of `s`.
inline std::string clip(const std::string& s, std::size_t max_chars) { return s.substr(0, max_chars); }

/// run_control_refusal (run_control.hpp) of a received RunControl.
[[nodiscard]] Refusal run_control_refusal(const aftc_msgs::RunControl& c, double loop_rate_hz);

}  // namespace aftc::dds
