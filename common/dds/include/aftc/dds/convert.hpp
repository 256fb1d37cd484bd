// The conversions between the pure cores' types (aftc/runtime) and the IDL messages, in one
// place: the nodes and the supervisor use these and copy no fields themselves. Every conversion
// copies values unchanged (a lockstep run over DDS equals aftc-sim bit for bit).
#pragma once

#include <string>

#include "aftc/dds/run_control.hpp"
#include "aftc/runtime/controller_core.hpp"
#include "aftc/runtime/fault_schedule.hpp"
#include "aftc/runtime/observer_core.hpp"
#include "aftc/runtime/plant_core.hpp"
#include "aftcPubSubTypes.h"

namespace aftc::dds {

inline unsigned char to_wire(ControllerType c) { return static_cast<unsigned char>(c); }
inline unsigned char to_wire(CompensationMode m) { return static_cast<unsigned char>(m); }
/// Returns false for a value outside the enum.
bool from_wire(unsigned char v, ControllerType& out);
bool from_wire(unsigned char v, CompensationMode& out);

/// FaultCommand <-> FaultEvent (time = at_time_s; the caller maps "now").
/// nullopt if the command is valid (out filled), else the reason it is refused.
[[nodiscard]] Refusal to_fault_event(const aftc_msgs::FaultCommand& c, FaultEvent& out);
/// The event's id is cut to the IDL bound (text::kId).
aftc_msgs::FaultCommand to_fault_command(const FaultEvent& e, unsigned vehicle_id, unsigned run_id);

/// The plant core's truth into the truth message: x, accelerations, deflections, tyre loads,
/// road, u_cmd, force, fault_n. Header, time and the command fields are the caller's.
void to_message(const PlantTruth& truth, aftc_msgs::PlantTruth& m);
/// Back: the core's truth of a truth message (t = t_s; wheel_lifted is not carried: false).
PlantTruth to_core(const aftc_msgs::PlantTruth& m);
/// The command a truth sample applied, as the controller sent it: uN, uC, f_hat_used,
/// fault_detected, compensation_on, estimate_valid, estimate_seq, command_latency_ns, and the
/// controller's and observer's stage stamps.
void copy_command(const aftc_msgs::ForceCommand& c, aftc_msgs::PlantTruth& m);
/// No command for this step: the controller's and observer's stage stamps are zero.
void clear_stage_stamps(aftc_msgs::PlantTruth& m);
/// The safe state applies no controller part: uN = uC = 0, compensation off.
void clear_controller_part(aftc_msgs::PlantTruth& m);

/// A controller step into its command: u, uN, uC, compensation weight/on, fault_detected from
/// the output; f_hat_used and estimate_valid from the input it used. Header, stamps, estimate_seq
/// and the modes are the caller's.
void to_message(const ControllerInput& in, const ControllerOutput& out, aftc_msgs::ForceCommand& m);
/// The controller's input from a sample (y) ...
void set_measurement(const aftc_msgs::SensorSample& s, ControllerInput& in);
/// ... and from an estimate (f_hat, residual_norm).
void set_estimate(const aftc_msgs::FaultEstimate& e, ControllerInput& in);
/// The controller's isolation per actuator carried by a truth sample (from its command).
std::array<IsolationState, 2> isolation_of(const aftc_msgs::PlantTruth& m);

/// An observer step into its estimate: f_hat, residual, residual_norm. Header, stamps and the
/// detected flag are the caller's.
void to_message(const ObserverOutput& out, aftc_msgs::FaultEstimate& m);

}  // namespace aftc::dds
