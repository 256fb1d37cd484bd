// aftc-plant: its health (ComponentHealth at 10 Hz): state, detail and counters of the run held.
#include <cstdio>
#include <string>

#include "../common/process.hpp"
#include "plant_node.hpp"

namespace aftc::plant {

std::string PlantNode::health_detail(long long now, unsigned long long foreign_commands, long long foreign_command_ns) const {
  std::string detail = run_.core ? ("run " + std::to_string(lifecycle_.run_id()) + " '" + run_.case_name + "' t = " +
                                    std::to_string(run_.k * period_s_).substr(0, 8) + " s")
                                 : std::string("idle");
  if (failed()) {
    char when[64];
    std::snprintf(when, sizeof when, "integration failed at t = %.6g s, zero force: ", failure_.t_s);
    return when + failure_.reason;
  }
  if (lifecycle_.running() && safe_state_.safe_state()) detail = "no controller: actuators at zero force; " + detail;
  if (schedule_.overruns() > 0 && now - schedule_.last_overrun_ns() < 1000000000LL) {
    detail = "plant behind its schedule (" + std::to_string(schedule_.overruns()) + " re-anchors); " + detail;
  }
  if (foreign_commands > 0 && now - foreign_command_ns < 1000000000LL) {
    detail = "second controller refused (" + std::to_string(foreign_commands) + " commands); " + detail;
  }
  return detail;
}

void PlantNode::publish_health() {
  if (!health_.due()) return;
  const long long now = dds::monotonic_ns();
  if (const auto rate = rate_.close(now)) measured_rate_hz_ = *rate;
  const unsigned long long foreign_commands = foreign_commands_;
  const long long foreign_command_ns = foreign_command_ns_;
  using dds::HealthState;
  const HealthState state = failed()                    ? HealthState::Failed
                            : !lifecycle_.running()    ? HealthState::Ready
                            : safe_state_.safe_state() ? HealthState::Degraded
                                                       : HealthState::Running;
  health_.set_state(state, health_detail(now, foreign_commands, foreign_command_ns));
  auto& h = health_.message();
  app::report_run(lifecycle_, h);
  h.seq(run_.k);
  h.loop_rate_hz(lifecycle_.running() ? measured_rate_hz_ : 0.0);
  h.late_commands(late_commands_);
  h.rejected_inputs(rejected_inputs_ + foreign_commands + clamped_commands_);
  h.late_samples(schedule_.late_publications());
  h.schedule_overruns(schedule_.overruns());
  // Deadline misses from the arrival stamps (stream_deadlines.hpp); the latency is the round
  // trip, sample published -> command at the plant, of every command of the run.
  deadlines_.report(now, h);
  const auto lat = round_trip_us_.summary();
  h.latency_p50_us(lat.p50);
  h.latency_p99_us(lat.p99);
  h.latency_p999_us(lat.p999);
  h.latency_max_us(lat.max);
  h.fault_commands_received(fault_commands_received_);
  if (run_.core) h.fault_n() = {run_.core->truth().fault_n[0], run_.core->truth().fault_n[1]};
  h.failed_run_id(failure_.run_id);
  h.failure_code(failure_.code);
  h.failure_t_s(failure_.t_s);
  health_.publish();
}

}  // namespace aftc::plant
