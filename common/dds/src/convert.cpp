#include "aftc/dds/convert.hpp"

#include <cmath>

#include "aftc/dds/topics.hpp"

namespace aftc::dds {

bool from_wire(unsigned char v, ControllerType& out) {
  if (v > 2) return false;
  out = static_cast<ControllerType>(v);
  return true;
}
bool from_wire(unsigned char v, CompensationMode& out) {
  if (v > 2) return false;
  out = static_cast<CompensationMode>(v);
  return true;
}

Refusal to_fault_event(const aftc_msgs::FaultCommand& c, FaultEvent& out) {
  if (c.actuator() > 2) return "unknown actuator " + std::to_string(c.actuator()) + " (0 front, 1 rear, 2 both)";
  if (c.kind() > 4) return "unknown fault kind " + std::to_string(c.kind());
  if (!std::isfinite(c.at_time_s())) return "event time is not finite";
  out.time_s = c.at_time_s();
  out.actuator = static_cast<Actuator>(c.actuator());
  out.kind = static_cast<FaultKind>(c.kind());
  out.value = c.value();
  out.id = c.id();
  FaultEvent check = out;
  if (check.time_s < 0) check.time_s = 0;  // "now" is valid
  const Status checked = check_fault_event(check);
  if (checked) return std::nullopt;
  return std::string(checked.reason) + " (value = " + std::to_string(check.value) + ")";
}

aftc_msgs::FaultCommand to_fault_command(const FaultEvent& e, unsigned vehicle_id, unsigned run_id) {
  aftc_msgs::FaultCommand c;
  c.vehicle_id(vehicle_id);
  c.id(clip(e.id, text::kId));
  c.run_id(run_id);
  c.actuator(static_cast<unsigned char>(e.actuator));
  c.kind(static_cast<unsigned char>(e.kind));
  c.value(e.value);
  c.at_time_s(e.time_s);
  return c;
}

void to_message(const PlantTruth& s, aftc_msgs::PlantTruth& m) {
  for (int i = 0; i < 8; ++i) m.x()[i] = s.x[i];
  m.zs_ddot(s.zs_ddot);
  m.phi_ddot(s.phi_ddot);
  m.defl() = {s.defl_f, s.defl_r};
  m.tire_load() = {s.tire_load_f, s.tire_load_r};
  m.road() = {s.road_f, s.road_r};
  m.u_cmd() = {s.u_cmd[0], s.u_cmd[1]};
  m.force() = {s.force[0], s.force[1]};
  m.fault_n() = {s.fault_n[0], s.fault_n[1]};
}

PlantTruth to_core(const aftc_msgs::PlantTruth& m) {
  PlantTruth s;
  s.t = m.t_s();
  for (int i = 0; i < 8; ++i) s.x[i] = m.x()[i];
  s.zs_ddot = m.zs_ddot();
  s.phi_ddot = m.phi_ddot();
  s.defl_f = m.defl()[0];
  s.defl_r = m.defl()[1];
  s.tire_load_f = m.tire_load()[0];
  s.tire_load_r = m.tire_load()[1];
  s.road_f = m.road()[0];
  s.road_r = m.road()[1];
  s.u_cmd = {m.u_cmd()[0], m.u_cmd()[1]};
  s.force = {m.force()[0], m.force()[1]};
  s.fault_n = {m.fault_n()[0], m.fault_n()[1]};
  return s;
}

void copy_command(const aftc_msgs::ForceCommand& c, aftc_msgs::PlantTruth& m) {
  m.uN() = c.uN();
  m.uC() = c.uC();
  m.f_hat_used() = c.f_hat_used();
  m.fault_detected(c.fault_detected());
  m.compensation_on(c.compensation_on());
  m.estimate_valid(c.estimate_valid());
  m.estimate_seq(c.estimate_seq());
  m.command_latency_ns(c.stamp_ns() - c.sample_stamp_ns());
  m.isolated_kind() = c.isolated_kind();
  m.effectiveness() = c.effectiveness();
  m.stuck_force() = c.stuck_force();
  m.isolated_since_s() = c.isolated_since_s();
  m.reconfigured() = c.reconfigured();
  m.command_seen() = c.command_seen();
  m.limited() = c.limited();
  m.preview() = c.preview();
  m.preview_weight(c.preview_weight());
  m.preview_confidence(c.preview_confidence());
  m.preview_state(c.preview_state());
  m.speed_measured(c.speed_measured());
  m.road_estimate(c.road_estimate());
  m.command_stamp_ns(c.stamp_ns());
  m.ctrl_sample_received_ns(c.sample_received_ns());
  m.ctrl_estimate_received_ns(c.estimate_received_ns());
  m.estimate_stamp_ns(c.estimate_stamp_ns());
  m.estimate_inputs_ns(c.estimate_inputs_ns());
}

void clear_stage_stamps(aftc_msgs::PlantTruth& m) {
  m.command_stamp_ns(0);
  m.ctrl_sample_received_ns(0);
  m.ctrl_estimate_received_ns(0);
  m.estimate_stamp_ns(0);
  m.estimate_inputs_ns(0);
}

void clear_controller_part(aftc_msgs::PlantTruth& m) {
  m.uN() = {0.0, 0.0};
  m.uC() = {0.0, 0.0};
  m.compensation_on(false);
  m.preview() = {0.0, 0.0};
  m.preview_weight(0);
  m.preview_confidence(0);
  m.preview_state(0);
  m.speed_measured(0);
  m.road_estimate(0);
}

void to_message(const ControllerInput& in, const ControllerOutput& out, aftc_msgs::ForceCommand& m) {
  for (int i = 0; i < 2; ++i) {
    m.u()[i] = out.u[i];
    m.uN()[i] = out.uN[i];
    m.uC()[i] = out.uC[i];
    m.f_hat_used()[i] = in.f_hat[i];
    const IsolationState& iso = out.isolation[i];
    m.isolated_kind()[i] = static_cast<unsigned char>(iso.kind);
    m.effectiveness()[i] = iso.effectiveness;
    m.stuck_force()[i] = iso.stuck_force_n;
    m.isolated_since_s()[i] = iso.since_s;
    m.reconfigured()[i] = out.reconfigured[i];
    m.command_seen()[i] = out.command_seen[i];
    m.limited()[i] = out.limited[i];
    m.preview()[i] = out.preview[i];
  }
  m.preview_weight(out.preview_weight);
  m.preview_confidence(out.preview_confidence);
  m.preview_state(static_cast<unsigned char>(out.preview_state));
  m.speed_measured(out.preview_speed_measured);
  m.road_estimate(out.road_height_front);
  m.compensation_weight(out.compensation_weight);
  m.compensation_on(out.compensation_on);
  m.fault_detected(out.fault_detected);
  m.estimate_valid(in.estimate_valid);
}

void set_measurement(const aftc_msgs::SensorSample& s, ControllerInput& in) {
  for (int i = 0; i < 4; ++i) in.y[i] = s.y()[i];
}

std::array<IsolationState, 2> isolation_of(const aftc_msgs::PlantTruth& m) {
  std::array<IsolationState, 2> out{};
  for (int i = 0; i < 2; ++i) {
    out[i].kind = m.isolated_kind()[i] <= 3 ? static_cast<IsolatedKind>(m.isolated_kind()[i]) : IsolatedKind::None;
    out[i].effectiveness = m.effectiveness()[i];
    out[i].stuck_force_n = m.stuck_force()[i];
    out[i].since_s = m.isolated_since_s()[i];
  }
  return out;
}

void set_estimate(const aftc_msgs::FaultEstimate& e, ControllerInput& in) {
  in.f_hat = {e.f_hat()[0], e.f_hat()[1]};
  in.residual_norm = e.residual_norm();
}

void to_message(const ObserverOutput& out, aftc_msgs::FaultEstimate& m) {
  m.f_hat() = {out.f_hat[0], out.f_hat[1]};
  m.residual() = {out.residual[0], out.residual[1], out.residual[2], out.residual[3]};
  m.residual_norm(out.residual_norm);
}

}  // namespace aftc::dds
