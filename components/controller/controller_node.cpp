#include "controller_node.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "../common/process.hpp"
#include "aftc/dds/convert.hpp"
#include "aftc/runtime/input_checks.hpp"

namespace aftc::controller {

ControllerNode::ControllerNode(const ControllerNodeConfig& config, const LoopGains& design, dds::Participant& p,
                               const app::LocalLinks& links)
    : config_(config),
      core_(design, config.rate_hz, config.diagnosis, config.type, config.mode, config.isolation, config.preview),
      plant_silence_(config.rate_hz),
      command_writer_(p, dds::topic::kCommand, "periodic_writer", config.rate_hz, config.vehicle_id),
      health_(p, config.vehicle_id, "controller"),
      links_(links),
      lifecycle_(app::RunLifecycle::Options{config.rate_hz}),
      gate_(config.settings.estimate_stale_samples, config.settings.settle_samples) {
  using dds::Polled;
  command_.vehicle_id(config.vehicle_id);
  sensor_reader_ = app::loop_input<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType>(
      links_.sensor, p, dds::topic::kSensor, config.rate_hz, config.vehicle_id,
      [this](const aftc_msgs::SensorSample& s, long long now) { on_sample(s, now); });
  // Handed over: the stream of the same loop rate as the commands.
  sensor_deadline_ms_ = (sensor_reader_ ? sensor_reader_->info() : command_writer_.info()).deadline_ms;
  estimate_reader_ = app::loop_input<aftc_msgs::FaultEstimate, aftc_msgs::FaultEstimatePubSubType>(
      links_.estimate, p, dds::topic::kEstimate, config.rate_hz, config.vehicle_id,
      [this](const aftc_msgs::FaultEstimate& e, long long now) { on_estimate(e, now, WriterId{}); });
  mode_reader_ = std::make_unique<dds::Reader<aftc_msgs::ModeCommand, aftc_msgs::ModeCommandPubSubType>>(
      Polled{}, p, dds::topic::kModeCommand, "state_command_reader", 0, config.vehicle_id);
  run_reader_ = std::make_unique<dds::Reader<aftc_msgs::RunControl, aftc_msgs::RunControlPubSubType>>(
      Polled{}, p, dds::topic::kRunControl, "state_command_reader", 0, config.vehicle_id);
  spdlog::info("command deadline {:.1f} ms ({})", command_writer_.info().deadline_ms,
               command_writer_.info().deadline_derived ? "derived from the rate" : "from the profile");
}

void ControllerNode::attach(app::Runner& runner) {
  rate_.restart(dds::monotonic_ns());
  if (sensor_reader_) runner.watch(*sensor_reader_);
  if (estimate_reader_) runner.watch(*estimate_reader_);
  runner.watch(*mode_reader_);
  runner.watch(*run_reader_);
  runner.add(*this);
}

void ControllerNode::on_sample(const aftc_msgs::SensorSample& s, long long received_ns) {
  if (s.vehicle_id() != config_.vehicle_id) return;  // another vehicle on the same domain
  if (samples_.size() > 256) samples_.pop_front();
  samples_.push_back({s, received_ns});
}

void ControllerNode::on_estimate(const aftc_msgs::FaultEstimate& e, long long received_ns, const WriterId& writer) {
  if (e.vehicle_id() != config_.vehicle_id || e.run_id() != lifecycle_.run_id()) return;
  if (estimates_.size() > 256) estimates_.erase(estimates_.begin());
  estimates_[e.seq()] = {e, received_ns};
  if (latest_estimate_ && e.seq() <= latest_estimate_->msg.seq()) return;  // not newer (a repeat)
  if (!latest_estimate_ || writer != estimate_writer_ || e.seq() != latest_estimate_->msg.seq() + 1) {
    unbroken_since_ = e.seq();  // another writer or a sample missing: a new stretch
  }
  estimate_writer_ = writer;
  latest_estimate_ = Arrived<aftc_msgs::FaultEstimate>{e, received_ns};
}

bool ControllerNode::take_inputs() {
  std::size_t n = 0;
  const unsigned vid = config_.vehicle_id;
  // The latest control of each kind for this vehicle (command-like topics), before the data.
  std::optional<aftc_msgs::RunControl> control;
  std::optional<aftc_msgs::ModeCommand> mode;
  n += run_reader_->take([&](const aftc_msgs::RunControl& c, const auto&) { if (c.vehicle_id() == vid) control = c; }, run_in_);
  n += mode_reader_->take([&](const aftc_msgs::ModeCommand& m, const auto&) { if (m.vehicle_id() == vid) mode = m; }, mode_in_);
  if (mode) on_mode(*mode);
  if (control) on_run_control(*control);
  if (estimate_reader_) {
    n += estimate_reader_->take([&](const aftc_msgs::FaultEstimate& e, const auto& info) {
      WriterId writer;
      for (std::size_t i = 0; i < writer.size(); ++i) writer[i] = info.publication_handle.value[i];
      on_estimate(e, dds::monotonic_ns(), writer);
    }, estimate_in_);
  }
  if (sensor_reader_) {
    n += sensor_reader_->take([&](const aftc_msgs::SensorSample& s, const auto&) { on_sample(s, dds::monotonic_ns()); }, sample_in_);
  }
  return n > 0;
}

void ControllerNode::reset_for_run(unsigned run_id) {
  core_.reset();
  last_sample_ns_ = 0;  // silence counts from the first sample of this run
  plant_silence_.set_realtime(lifecycle_.timing() == dds::Timing::Realtime);
  run_ended_ = false;
  estimates_.clear();
  latest_estimate_.reset();
  while (!samples_.empty() && samples_.front().msg.run_id() != run_id) samples_.pop_front();
  gate_.reset();
  processed_in_run_ = false;
  last_seq_ = 0;
  latency_us_.reset();
}

bool ControllerNode::drain() {
  bool answered = false;
  while (!samples_.empty()) {
    const Arrived<aftc_msgs::SensorSample> arrived = samples_.front();
    const aftc_msgs::SensorSample& s = arrived.msg;
    const app::SampleRun run = lifecycle_.sample_run(s.run_id(), dds::monotonic_ns());
    if (run == app::SampleRun::Straggler) {
      samples_.pop_front();  // a straggler of the previous run, just after a prepare
      continue;
    }
    if (run == app::SampleRun::Other) {
      // A run we were not prepared for (live system, or we restarted): join it.
      lifecycle_.joined(s.run_id());
      reset_for_run(s.run_id());
      run_samples_ = 0;  // a live run: until stopped
      deadlines_.arm(sensor_deadline_ms_, command_writer_.info().deadline_ms);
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
    if (lifecycle_.timing() == dds::Timing::Lockstep && s.seq() > 0 && !estimates_.count(s.seq())) break;  // wait for f_hat_k
    samples_.pop_front();
    deadlines_.input.arrived(arrived.received_ns);
    process_sample(arrived);
    answered = true;
  }
  return answered;
}

void ControllerNode::reject(unsigned long long seq, const char* reason) {
  ++rejected_inputs_;
  reject_log_.log(seq, reason);  // rate-limited per reason: never floods, names each rule once
}

void ControllerNode::set_estimate_stamps(const Arrived<aftc_msgs::FaultEstimate>& e) {
  command_.estimate_received_ns(e.received_ns);
  command_.estimate_stamp_ns(e.msg.stamp_ns());
  command_.estimate_inputs_ns(e.msg.inputs_ns());
}

unsigned long long ControllerNode::choose_estimate(unsigned long long k, ControllerInput& in) {
  in.estimate_valid = true;
  set_estimate_stamps(Arrived<aftc_msgs::FaultEstimate>{});  // none used (yet)
  if (k == 0) {
    in.f_hat = {0, 0};  // the observer starts from zero: f_hat_0 = 0 exactly
    return k;           // lockstep and k = 0: the estimate of this very sample
  }
  if (lifecycle_.timing() == dds::Timing::Lockstep) {
    auto it = estimates_.find(k);
    dds::set_estimate(it->second.msg, in);
    set_estimate_stamps(it->second);
    estimates_.erase(estimates_.begin(), it);
    return k;
  }
  // Realtime: the newest estimate, if fresh (EstimateGate: staleness and settling).
  const unsigned long long estimate_seq = latest_estimate_ ? latest_estimate_->msg.seq() : 0;
  const auto v = gate_.update(k, latest_estimate_.has_value(), estimate_seq, unbroken_since_);
  if (v.fresh) {
    dds::set_estimate(latest_estimate_->msg, in);
    set_estimate_stamps(*latest_estimate_);
  } else {
    ++stale_estimates_;
  }
  in.estimate_valid = v.valid;
  if (v.change == EstimateGate::Change::Settled) {
    spdlog::info("observer estimates settled at sample {} ({} fresh samples): compensation allowed again", k,
                 gate_.fresh_streak());
  } else if (v.change == EstimateGate::Change::Resumed) {
    spdlog::info("observer estimates back at sample {}, unbroken since sample {}: compensation allowed again", k,
                 unbroken_since_);
  } else if (v.change == EstimateGate::Change::Lost) {
    spdlog::warn("no fresh fault estimate at sample {}: observer lost, Controller I only", k);
  }
  return estimate_seq;
}

void ControllerNode::process_sample(const Arrived<aftc_msgs::SensorSample>& arrived) {
  const aftc_msgs::SensorSample& s = arrived.msg;
  const unsigned long long k = s.seq();
  ControllerInput in;
  dds::set_measurement(s, in);
  in.u_applied_prev = {s.u_applied_prev()[0], s.u_applied_prev()[1]};  // a late command was replaced by the held one
  in.u_applied_known = true;
  const unsigned long long estimate_seq = choose_estimate(k, in);
  ControllerOutput out;
  if (!core_.step(in, s.t_s(), out)) {
    ++rejected_inputs_;
    spdlog::warn("sample {} rejected (non-finite value); no command sent", k);
    return;
  }
  last_output_ = out;
  if (out.compensation_on != compensation_logged_) {  // each switch of compensation, with its sample
    compensation_logged_ = out.compensation_on;
    spdlog::info("compensation {} at sample {}", out.compensation_on ? "on" : "off", k);
  }
  command_.run_id(s.run_id());
  command_.seq(k);
  command_.t_s(s.t_s());
  command_.sample_stamp_ns(s.stamp_ns());
  command_.sample_received_ns(arrived.received_ns);
  dds::to_message(in, out, command_);
  command_.estimate_seq(estimate_seq);
  command_.controller_type(dds::to_wire(core_.type()));
  command_.compensation_mode(dds::to_wire(core_.mode()));
  command_.reconfigure(core_.reconfigure());
  command_.stamp_ns(dds::monotonic_ns());
  app::publish_loop_message(command_writer_, links_.command, command_);
  deadlines_.output.arrived(command_.stamp_ns());
  if (run_samples_ > 0 && k + 1 >= run_samples_) {  // the run's last sample: its streams end here
    deadlines_.disarm();
    run_ended_ = true;
  }
  latency_us_.record((command_.stamp_ns() - s.stamp_ns()) * 1e-3);
  last_seq_ = k;
  processed_in_run_ = true;
  last_sample_ns_ = dds::monotonic_ns();
  plant_silence_.sample_handled();
  ++processed_;
  rate_.count();
}

void ControllerNode::on_mode(const aftc_msgs::ModeCommand& mode) {
  ControllerType t;
  CompensationMode m;
  if (dds::from_wire(mode.controller_type(), t) && dds::from_wire(mode.compensation_mode(), m)) {
    core_.set_type(t);
    core_.set_mode(m);
    spdlog::info("mode '{}': controller {}, compensation {}", std::string(mode.id()), to_string(t), to_string(m));
    apply_preview_mode(mode);
  } else {
    ++rejected_inputs_;
    spdlog::warn("mode command '{}' rejected: unknown controller/compensation value", std::string(mode.id()));
  }
}

void ControllerNode::apply_preview_mode(const aftc_msgs::ModeCommand& mode) {
  if (mode.speed_m_s() > 0 && std::isfinite(mode.speed_m_s())) {
    core_.set_speed(mode.speed_m_s());
    spdlog::info("mode '{}': the preview believes {:.2f} m/s", std::string(mode.id()), mode.speed_m_s());
  }
  if (mode.preview() == 1 || mode.preview() == 2) {
    core_.set_preview(mode.preview() == 1);
    spdlog::info("mode '{}': preview {}", std::string(mode.id()), mode.preview() == 1 ? "on" : "off");
  }
  if ((mode.speed_m_s() > 0 || mode.preview() != 0) && !core_.has_preview()) {
    spdlog::warn("mode '{}': these gains have no wheelbase preview (speed and preview ignored)", std::string(mode.id()));
  }
}

void ControllerNode::on_run_control(const aftc_msgs::RunControl& c) {
  const app::RunDecision d = app::decide_run_control(lifecycle_, c);
  if (d.stop) deadlines_.disarm();  // the samples end with the run: no deadline after it
  if (!d.prepare) return;  // refused (it carries on as it was), a Stop, or the run it holds
  ControllerType t;
  CompensationMode m;
  if (dds::from_wire(c.controller_type(), t)) core_.set_type(t);
  if (dds::from_wire(c.compensation_mode(), m)) core_.set_mode(m);
  core_.set_reconfigure(c.reconfigure());
  core_.set_preview(c.preview() && config_.preview.enabled);
  lifecycle_.prepared(c.run_id(), dds::timing_of(c.timing()), dds::monotonic_ns());
  reset_for_run(c.run_id());
  arm_deadlines(dds::timing_of(c.timing()), c.duration_s());
  spdlog::info("run {} '{}' prepared: controller {}, compensation {}, reconfiguration {}", c.run_id(),
               std::string(c.case_name()), to_string(core_.type()), to_string(core_.mode()),
               core_.reconfigure() ? "on" : "off");
}

void ControllerNode::arm_deadlines(dds::Timing timing, double duration_s) {
  run_samples_ = duration_s > 0 ? static_cast<unsigned long long>(std::llround(duration_s * config_.rate_hz)) : 0;
  if (timing == dds::Timing::Realtime) {
    deadlines_.arm(sensor_deadline_ms_, command_writer_.info().deadline_ms);
  } else {
    deadlines_.not_applicable();  // a lockstep step has no deadline
  }
}

void ControllerNode::publish_health() {
  const long long now = dds::monotonic_ns();
  const bool holds = lifecycle_.holds_run();
  // Plant lost (or a run ended): no sample for 5 periods (lockstep: 10 and at least 100 ms).
  const bool plant_silent = holds && !run_ended_ && plant_silence_.update(now, last_sample_ns_, last_seq_, "no commands");
  const std::string run = std::to_string(lifecycle_.run_id());
  const std::string observer_lost = "observer lost: Controller I only (run " + run + ")";
  health_.set_state(!holds                           ? dds::HealthState::Ready
                    : (gate_.lost() || plant_silent) ? dds::HealthState::Degraded
                                                     : dds::HealthState::Running,
                    !holds         ? std::string("waiting for samples")
                    : plant_silent ? plant_silence_.detail() + (gate_.lost() ? "; " + observer_lost : std::string())
                    : gate_.lost() ? observer_lost
                                   : "run " + run);
  auto& h = health_.message();
  app::report_run(lifecycle_, h);
  h.seq(last_seq_);
  h.loop_rate_hz(rate_.close(now).value_or(0.0));
  deadlines_.report(now, h);
  h.rejected_inputs(rejected_inputs_);
  const auto lat = latency_us_.summary();
  h.latency_p50_us(lat.p50);
  h.latency_p99_us(lat.p99);
  h.latency_p999_us(lat.p999);
  h.latency_max_us(lat.max);
  h.f_hat() = {command_.f_hat_used()[0], command_.f_hat_used()[1]};
  h.compensation_on(last_output_.compensation_on);
  h.controller_type(dds::to_wire(core_.type()));
  h.compensation_mode(dds::to_wire(core_.mode()));
  h.isolated_kind() = command_.isolated_kind();
  h.preview_state(command_.preview_state());
  h.preview_confidence(command_.preview_confidence());
  h.speed_believed(core_.preview() ? core_.preview()->speed() : 0.0);
  h.speed_measured(command_.speed_measured());
  h.effectiveness() = command_.effectiveness();
  h.stuck_force() = command_.stuck_force();
  h.isolated_since_s() = command_.isolated_since_s();
  h.limited_commands() = {static_cast<unsigned long long>(core_.limited_samples(0)),
                          static_cast<unsigned long long>(core_.limited_samples(1))};
  health_.publish();
}

app::PollResult ControllerNode::poll(long long now_ns) noexcept {  // each input is stamped when taken
  app::PollResult r;
  r.progressed = take_inputs();
  r.progressed = drain() || r.progressed;
  // A silent plant is declared (health published) the moment its bound passes.
  const bool watch = lifecycle_.holds_run() && !run_ended_;
  if (health_.due() || (watch && plant_silence_.declare_due(now_ns, last_sample_ns_))) publish_health();
  r.next_ns = watch ? plant_silence_.wake_ns(health_.next_due_ns(), last_sample_ns_) : health_.next_due_ns();
  return r;
}

void ControllerNode::stopping() noexcept {
  health_.publish_state(dds::HealthState::Stopping, "stopping");
  spdlog::info("stopped cleanly ({} commands, {} rejected inputs, {} stale estimates)", processed_, rejected_inputs_,
               stale_estimates_);
}

int ControllerNode::run(const std::atomic<bool>& stop) { return app::run_alone(*this, stop); }

}  // namespace aftc::controller
