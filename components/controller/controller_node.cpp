#include "controller_node.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "../common/process.hpp"
#include "aftc/runtime/input_checks.hpp"

namespace aftc::controller {

ControllerNode::ControllerNode(const ControllerNodeConfig& config, const LoopGains& design, dds::Participant& p)
    : config_(config),
      core_(design, config.rate_hz, config.diagnosis, config.type, config.mode),
      plant_silence_(config.rate_hz),
      command_writer_(p, dds::topic::kCommand, "periodic_writer", config.rate_hz),
      health_(p, config.vehicle_id, "controller"),
      gate_(config.settings.estimate_stale_samples, config.settings.settle_samples) {
  const unsigned vid = config.vehicle_id;
  sensor_reader_ = std::make_unique<dds::Reader<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType>>(
      p, dds::topic::kSensor, "periodic_reader",
      [this, vid](const aftc_msgs::SensorSample& s) {
        if (s.vehicle_id() != vid) return;
        std::lock_guard<std::mutex> lock(mutex_);
        if (samples_.size() > 256) samples_.pop_front();
        samples_.push_back(s);
        drain_locked();  // process in the listener: the shortest path from sample to command
        cv_.notify_all();
      },
      config.rate_hz);
  estimate_reader_ = std::make_unique<dds::Reader<aftc_msgs::FaultEstimate, aftc_msgs::FaultEstimatePubSubType>>(
      p, dds::topic::kEstimate, "periodic_reader",
      [this, vid](const aftc_msgs::FaultEstimate& e) {
        if (e.vehicle_id() != vid) return;
        std::lock_guard<std::mutex> lock(mutex_);
        if (e.run_id() != run_id_) return;
        if (estimates_.size() > 256) estimates_.erase(estimates_.begin());
        estimates_[e.seq()] = e;
        if (!latest_estimate_ || e.seq() >= latest_estimate_->seq()) latest_estimate_ = e;
        drain_locked();
        cv_.notify_all();
      },
      config.rate_hz);
  mode_reader_ = dds::latest_sample_reader<aftc_msgs::ModeCommand, aftc_msgs::ModeCommandPubSubType>(
      p, dds::topic::kModeCommand, "state_command_reader", config.vehicle_id, mutex_, cv_, mode_inbox_);
  run_reader_ = dds::latest_sample_reader<aftc_msgs::RunControl, aftc_msgs::RunControlPubSubType>(
      p, dds::topic::kRunControl, "state_command_reader", config.vehicle_id, mutex_, cv_, run_inbox_);
  command_.vehicle_id(vid);
  spdlog::info("command deadline {:.1f} ms ({})", command_writer_.info().deadline_ms,
               command_writer_.info().deadline_derived ? "derived from the rate" : "from the profile");
}

ControllerNode::~ControllerNode() {
  sensor_reader_.reset();
  estimate_reader_.reset();
  mode_reader_.reset();
  run_reader_.reset();
}

void ControllerNode::reset_for_run(unsigned run_id, dds::Timing timing) {
  core_.reset();
  run_id_ = run_id;
  last_sample_ns_ = 0;  // silence counts from the first sample of this run
  estimates_.clear();
  latest_estimate_.reset();
  while (!samples_.empty() && samples_.front().run_id() != run_id) samples_.pop_front();
  timing_ = timing;
  have_run_ = true;
  gate_.reset();
  processed_in_run_ = false;
  last_seq_ = 0;
  latency_us_.reset();
}

void ControllerNode::drain_locked() {
  while (!samples_.empty()) {
    const aftc_msgs::SensorSample s = samples_.front();
    if (have_run_ && s.run_id() != run_id_ && dds::monotonic_ns() - prepared_ns_ < 1000000000LL) {
      samples_.pop_front();  // a straggler of the previous run, just after a prepare
      continue;
    }
    if (!have_run_ || s.run_id() != run_id_) {
      // A run we were not prepared for (live system, or we restarted): join it.
      reset_for_run(s.run_id(), dds::Timing::Realtime);
      spdlog::info("joined run {} at sample {} (realtime)", s.run_id(), s.seq());
    }
    if (processed_in_run_ && s.seq() <= last_seq_) {
      samples_.pop_front();  // duplicated or out of order: answered already
      reject(s.seq(), "duplicated or out-of-order sequence number");
      continue;
    }
    if (const Status checked = check_measurement({s.y()[0], s.y()[1], s.y()[2], s.y()[3]}, InputLimits{}); !checked) {
      samples_.pop_front();  // no command for it: the plant holds the previous one
      reject(s.seq(), checked.reason);
      continue;
    }
    if (timing_ == dds::Timing::Lockstep && s.seq() > 0 && !estimates_.count(s.seq())) return;  // wait for f_hat_k
    samples_.pop_front();
    process_sample(s);
  }
}

void ControllerNode::reject(unsigned long long seq, const char* reason) {
  ++rejected_inputs_;
  if (rejected_inputs_ == 1 || rejected_inputs_ % 1000 == 0) {  // rate-limited: never flood the log
    spdlog::warn("sample {} rejected: {} ({} rejected so far)", seq, reason, rejected_inputs_);
  }
}

void ControllerNode::process_sample(const aftc_msgs::SensorSample& s) {
  const unsigned long long k = s.seq();
  ControllerInput in;
  for (int i = 0; i < 4; ++i) in.y[i] = s.y()[i];
  in.estimate_valid = true;
  unsigned long long estimate_seq = k;  // lockstep and k = 0: the estimate of this very sample
  if (k == 0) {
    in.f_hat = {0, 0};  // the observer starts from zero: f_hat_0 = 0 exactly
  } else if (timing_ == dds::Timing::Lockstep) {
    auto it = estimates_.find(k);
    in.f_hat = {it->second.f_hat()[0], it->second.f_hat()[1]};
    in.residual_norm = it->second.residual_norm();
    estimates_.erase(estimates_.begin(), it);
  } else {
    // Realtime: the newest estimate, if fresh (EstimateGate: staleness and settling).
    estimate_seq = latest_estimate_ ? latest_estimate_->seq() : 0;
    const auto v = gate_.update(k, latest_estimate_.has_value(), estimate_seq);
    if (v.fresh) {
      in.f_hat = {latest_estimate_->f_hat()[0], latest_estimate_->f_hat()[1]};
      in.residual_norm = latest_estimate_->residual_norm();
    } else {
      ++stale_estimates_;
    }
    in.estimate_valid = v.valid;
    if (v.change == EstimateGate::Change::Settled) {
      spdlog::info("observer estimates settled ({} fresh samples): compensation allowed again", gate_.fresh_streak());
    } else if (v.change == EstimateGate::Change::Lost) {
      spdlog::warn("no fresh fault estimate at sample {}: observer lost, Controller I only", k);
    }
  }
  ControllerOutput out;
  if (!core_.step(in, s.t_s(), out)) {
    ++rejected_inputs_;
    spdlog::warn("sample {} rejected (non-finite value); no command sent", k);
    return;
  }
  last_output_ = out;
  command_.run_id(s.run_id());
  command_.seq(k);
  command_.t_s(s.t_s());
  command_.sample_stamp_ns(s.stamp_ns());
  for (int i = 0; i < 2; ++i) {
    command_.u()[i] = out.u[i];
    command_.uN()[i] = out.uN[i];
    command_.uC()[i] = out.uC[i];
    command_.f_hat_used()[i] = in.f_hat[i];
  }
  command_.compensation_weight(out.compensation_weight);
  command_.compensation_on(out.compensation_on);
  command_.fault_detected(out.fault_detected);
  command_.estimate_valid(in.estimate_valid);
  command_.estimate_seq(estimate_seq);
  command_.controller_type(dds::to_wire(core_.type()));
  command_.compensation_mode(dds::to_wire(core_.mode()));
  command_.stamp_ns(dds::monotonic_ns());
  command_writer_.write(command_);
  latency_us_.record((command_.stamp_ns() - s.stamp_ns()) * 1e-3);
  last_seq_ = k;
  processed_in_run_ = true;
  last_sample_ns_ = dds::monotonic_ns();
  ++processed_;
  ++rate_window_count_;
}

int ControllerNode::run(const std::atomic<bool>& stop) {
  stop_ = &stop;
  rate_window_ns_ = dds::monotonic_ns();
  while (!stop_->load()) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, std::chrono::milliseconds(20), [&] { return run_inbox_ || mode_inbox_; });
    std::optional<aftc_msgs::RunControl> control;
    std::optional<aftc_msgs::ModeCommand> mode;
    control.swap(run_inbox_);
    mode.swap(mode_inbox_);
    if (mode) {
      ControllerType t;
      CompensationMode m;
      if (dds::from_wire(mode->controller_type(), t) && dds::from_wire(mode->compensation_mode(), m)) {
        core_.set_type(t);
        core_.set_mode(m);
        spdlog::info("mode '{}': controller {}, compensation {}", std::string(mode->id()), to_string(t), to_string(m));
      } else {
        ++rejected_inputs_;
        spdlog::warn("mode command '{}' rejected: unknown controller/compensation value", std::string(mode->id()));
      }
    }
    if (control && static_cast<dds::RunAction>(control->action()) != dds::RunAction::Stop) {
      if (app::refuse_run_control(*control, health_.message(), config_.rate_hz)) control.reset();  // carries on as it was
    }
    if (control && static_cast<dds::RunAction>(control->action()) != dds::RunAction::Stop) {
      ControllerType t;
      CompensationMode m;
      const bool fresh = !(have_run_ && control->run_id() == run_id_ && last_seq_ > 0);
      if (fresh) {
        if (dds::from_wire(control->controller_type(), t)) core_.set_type(t);
        if (dds::from_wire(control->compensation_mode(), m)) core_.set_mode(m);
        reset_for_run(control->run_id(), control->timing() == 1 ? dds::Timing::Lockstep : dds::Timing::Realtime);
        prepared_ns_ = dds::monotonic_ns();
        spdlog::info("run {} '{}' prepared: controller {}, compensation {}", control->run_id(),
                     std::string(control->case_name()), to_string(core_.type()), to_string(core_.mode()));
      }
    }
    drain_locked();
    if (health_.due()) {
      const long long now = dds::monotonic_ns();
      measured_rate_hz_ = rate_window_count_ / std::max(1e-9, (now - rate_window_ns_) * 1e-9);
      rate_window_ns_ = now;
      rate_window_count_ = 0;
      auto& h = health_.message();
      const auto lat = latency_us_.summary();
      // Plant lost (or a run ended): no sample for 10 periods and at least 100 ms.
      const bool plant_silent = have_run_ && plant_silence_.update(now, last_sample_ns_, last_seq_, "no commands");
      h.state(static_cast<unsigned char>(!have_run_ ? dds::HealthState::Ready
                                         : (gate_.lost() || plant_silent) ? dds::HealthState::Degraded
                                                                            : dds::HealthState::Running));
      h.detail(!have_run_      ? std::string("waiting for samples")
               : plant_silent   ? plant_silence_.detail()
               : gate_.lost() ? "observer lost: Controller I only (run " + std::to_string(run_id_) + ")"
                                : "run " + std::to_string(run_id_));
      h.run_id(run_id_);
      h.seq(last_seq_);
      h.loop_rate_hz(measured_rate_hz_);
      h.deadline_missed_reader(sensor_reader_->deadline_missed());
      h.deadline_missed_writer(command_writer_.deadline_missed());
      h.rejected_inputs(rejected_inputs_);
      h.latency_p50_us(lat.p50);
      h.latency_p99_us(lat.p99);
      h.latency_max_us(lat.max);
      h.f_hat() = {command_.f_hat_used()[0], command_.f_hat_used()[1]};
      h.compensation_on(last_output_.compensation_on);
      h.controller_type(dds::to_wire(core_.type()));
      h.compensation_mode(dds::to_wire(core_.mode()));
      health_.publish();
    }
  }
  health_.publish_state(dds::HealthState::Stopping, "stopping");
  spdlog::info("stopped cleanly ({} commands, {} rejected inputs, {} stale estimates)", processed_, rejected_inputs_,
               stale_estimates_);
  return app::kExitOk;
}

}  // namespace aftc::controller
