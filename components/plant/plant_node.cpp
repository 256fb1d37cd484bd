#include "plant_node.hpp"

#include <chrono>
#include <spdlog/spdlog.h>

#include <cstdio>

#include <cmath>

#include "../common/process.hpp"
#include "aftc/dds/convert.hpp"
#include "aftc/runtime/input_checks.hpp"

namespace aftc::plant {

namespace {
bool finite2(const std::array<double, 2>& v) { return std::isfinite(v[0]) && std::isfinite(v[1]); }
}  // namespace

PlantNode::PlantNode(const PlantNodeConfig& config, dds::Participant& p, const app::LocalLinks& links)
    : config_(config),
      model_(build_halfcar_model(config.scenario.vehicle.vehicle)),
      period_s_(1.0 / config.rate_hz),
      schedule_(period_s_, config.settings.command_budget_fraction, config.settings.max_lag_periods),
      sensor_writer_(p, dds::topic::kSensor, "periodic_writer", config.rate_hz, config.vehicle_id),
      truth_batch_writer_(p, dds::topic::kTruthBatch, "truth_batch_writer", 0, config.vehicle_id),
      health_(p, config.vehicle_id, "plant"),
      links_(links),
      autostart_pending_(config.autostart),
      lifecycle_(app::RunLifecycle::Options{config.rate_hz}),
      safe_state_(config.settings.safe_state_periods) {
  using dds::Polled;
  // Handed over from the controller of this process: no second one can be heard.
  command_reader_ = app::loop_input<aftc_msgs::ForceCommand, aftc_msgs::ForceCommandPubSubType>(
      links_.command, p, dds::topic::kCommand, config.rate_hz, config.vehicle_id, [this](const aftc_msgs::ForceCommand& c, long long now) {
        if (c.vehicle_id() == config_.vehicle_id) on_command(c, now);
      });
  // Handed over: the stream of the same loop rate as the samples.
  command_deadline_ms_ = (command_reader_ ? command_reader_->info() : sensor_writer_.info()).deadline_ms;
  fault_reader_ = std::make_unique<dds::Reader<aftc_msgs::FaultCommand, aftc_msgs::FaultCommandPubSubType>>(
      Polled{}, p, dds::topic::kFaultCommand, "fault_command_reader", 0, config.vehicle_id);
  run_reader_ = std::make_unique<dds::Reader<aftc_msgs::RunControl, aftc_msgs::RunControlPubSubType>>(
      Polled{}, p, dds::topic::kRunControl, "state_command_reader", 0, config.vehicle_id);
  spdlog::info("sensor deadline {:.1f} ms ({}), command deadline {:.1f} ms", sensor_writer_.info().deadline_ms,
               sensor_writer_.info().deadline_derived ? "derived from the rate" : "from the profile", command_deadline_ms_);
  sample_.vehicle_id(config.vehicle_id);
  truth_.vehicle_id(config.vehicle_id);
  batch_.vehicle_id(config.vehicle_id);
  batch_.truths().reserve(dds::text::kTruthBatch);
}

void PlantNode::attach(app::Runner& runner) {
  if (command_reader_) runner.watch(*command_reader_);
  runner.watch(*fault_reader_);
  runner.watch(*run_reader_);
  runner.add(*this);
}

void PlantNode::prepare(unsigned run_id, dds::Timing timing, double duration_s, const std::string& name) {
  flush_truth();  // the last steps of the run held go to the recorder first
  RoadConfig road = config_.scenario.road;
  const double road_duration = duration_s > 0 ? duration_s : config_.scenario.duration_s;
  road.repeat = duration_s <= 0;  // a run without an end drives the scenario's road again and again
  auto new_road = std::make_unique<RoadProfile>(road, road_duration);
  std::vector<FaultEvent> faults = pending_faults_[run_id];
  auto core = std::make_unique<PlantCore>(model_, config_.scenario.plant, *new_road, faults);
  commands_run_ = run_id;
  commands_.clear();
  round_trip_us_.reset();
  late_seq_ = ~0ULL;
  late_received_ns_ = 0;
  arrivals_ = Arrivals{};
  deadlines_.not_applicable();  // armed when a real-time run starts
  run_.core = std::move(core);
  run_.road = std::move(new_road);
  run_.duration_s = duration_s;
  run_.case_name = name;
  run_.k = 0;
  lifecycle_.prepared(run_id, timing, dds::monotonic_ns());
  u_held_ = {0, 0};
  safe_state_.reset();
  spdlog::info("run {} '{}' prepared ({}, {} s, {} scheduled fault events)", run_id, name,
               timing == dds::Timing::Lockstep ? "lockstep" : "realtime", duration_s, faults.size());
}

bool PlantNode::try_prepare(unsigned run_id, dds::Timing timing, double duration_s, const std::string& name) {
  try {
    prepare(run_id, timing, duration_s, name);
    return true;
  } catch (const std::exception& e) {  // e.g. a road file gone since start, or no memory for the road
    // prepare() builds everything before it changes any state: the plant carries on as it was.
    lifecycle_.refuse(run_id, std::string("cannot prepare the run: ") + e.what());
    spdlog::error("run {} refused: cannot prepare it: {}", run_id, e.what());
    return false;
  }
}

void PlantNode::start_run(long long now_ns) {
  lifecycle_.started();
  if (lifecycle_.timing() == dds::Timing::Realtime) {
    deadlines_.arm(command_deadline_ms_, sensor_writer_.info().deadline_ms);
  } else {
    deadlines_.not_applicable();
  }
  schedule_.start(run_.k, now_ns);
  rate_.restart(now_ns);
  publish_sample();
}

dds::Refusal PlantNode::schedule_fault(const aftc_msgs::FaultCommand& c, FaultEvent& e) {
  if (dds::Refusal refusal = dds::to_fault_event(c, e)) return refusal;
  const bool for_current = c.run_id() == 0 || (run_.core && c.run_id() == lifecycle_.run_id());
  if (for_current && run_.core) {
    const double now = run_.core->time();
    if (e.time_s < 0) e.time_s = now;
    if (e.time_s + 1e-12 < now) {
      return "event time " + std::to_string(e.time_s) + " s is in the past (now " + std::to_string(now) + " s)";
    }
    if (!run_.core->faults().add(e)) return std::string("refused by the fault schedule");
    return std::nullopt;
  }
  if (e.time_s < 0) e.time_s = 0;
  auto& list = pending_faults_[c.run_id()];
  if (list.size() >= 1024) return "too many pending events for run " + std::to_string(c.run_id());
  list.push_back(e);
  return std::nullopt;
}

void PlantNode::apply_fault(const aftc_msgs::FaultCommand& c) {
  // The same command can arrive twice (from the sender and from the supervisor that keeps the
  // fault state for late joiners): apply each id once per run.
  const std::string id(c.id());
  if (!id.empty() && !applied_fault_ids_.insert(std::to_string(c.run_id()) + "/" + id).second) return;
  ++fault_commands_received_;
  FaultEvent e;
  const dds::Refusal refusal = schedule_fault(c, e);
  auto& h = health_.message();
  h.last_fault_command_id(id);
  h.last_fault_command_accepted(!refusal);
  h.last_fault_command_reason(dds::clip(refusal.value_or(""), dds::text::kFaultReason));
  if (!refusal) {
    spdlog::info("fault command '{}' accepted: {} {} value {} at {} s (run {})", id, to_string(e.actuator),
                 to_string(e.kind), e.value, e.time_s, c.run_id());
  } else {
    ++rejected_inputs_;
    spdlog::warn("fault command '{}' rejected: {}", id, *refusal);
  }
}

bool PlantNode::take_inputs() {
  std::size_t n = 0;
  const unsigned vid = config_.vehicle_id;
  // Faults before the run control: faults for run R are stored as pending and picked up by
  // prepare(R); faults for the running run are added directly.
  n += fault_reader_->take([&](const aftc_msgs::FaultCommand& c, const auto&) { if (c.vehicle_id() == vid) apply_fault(c); }, fault_in_);
  std::optional<aftc_msgs::RunControl> control;  // the latest for this vehicle
  n += run_reader_->take([&](const aftc_msgs::RunControl& c, const auto&) { if (c.vehicle_id() == vid) control = c; }, run_in_);
  if (control) on_run_control(*control);
  if (command_reader_) {
    n += command_reader_->take(
        [&](const aftc_msgs::ForceCommand& c, const eprosima::fastdds::dds::SampleInfo& info) {
          if (c.vehicle_id() != vid) return;  // another vehicle on the same domain
          const long long taken_ns = dds::monotonic_ns();  // when taken: never before it was there
          if (accept_writer(info.publication_handle, taken_ns)) on_command(c, taken_ns);
        },
        command_in_);
  }
  return n > 0;
}

void PlantNode::on_run_control(const aftc_msgs::RunControl& c) {
  const app::RunDecision d = app::decide_run_control(lifecycle_, c);
  if (d.stop) {
    if (run_.core) spdlog::info("run {} stopped at sample {}", lifecycle_.run_id(), run_.k);
    run_.core.reset();
    lifecycle_.stopped();
    end_monitoring();
    return;
  }
  // A run this plant cannot do is refused (health refused_run_id and refusal_reason), and the
  // plant carries on as it was.
  if (d.refused) return;
  if (d.prepare && d.start) {
    // A Start of a run this plant never prepared: the run began with another plant process (a
    // supervisor starts a run only once its plant acknowledged the prepare; a restarted plant
    // receives the last Start as a late joiner). The vehicle's state died with that plant: this
    // one does not re-run the run from its beginning under the same id, and waits, at rest, for a
    // new run.
    const std::string reason = "run " + std::to_string(c.run_id()) +
                               " was started with another plant process: a plant steps only a run it prepared";
    lifecycle_.refuse(c.run_id(), reason);
    spdlog::warn("{}", reason);
    return;
  }
  if (d.prepare && !try_prepare(c.run_id(), dds::timing_of(c.timing()), c.duration_s(), std::string(c.case_name()))) {
    return;
  }
  if (d.start) {
    spdlog::info("run {} started", lifecycle_.run_id());
    start_run(dds::monotonic_ns());
  }
}

void PlantNode::publish_sample() {
  const auto& y = run_.core->measurement();
  sample_.run_id(lifecycle_.run_id());
  sample_.seq(run_.k);
  sample_.t_s(run_.k * period_s_);
  for (int i = 0; i < 4; ++i) sample_.y()[i] = y[i];
  sample_.u_applied_prev() = {u_held_[0], u_held_[1]};
  sample_.stamp_ns(dds::monotonic_ns());
  app::publish_loop_message(sensor_writer_, links_.sensor, sample_);
  deadlines_.output.arrived(sample_.stamp_ns());
  if (lifecycle_.timing() == dds::Timing::Realtime) {
    phase_ = Phase::AwaitCommand;
    budget_ns_ = schedule_.command_deadline_ns(run_.k, sample_.stamp_ns());
  }
}

bool PlantNode::step_realtime(long long now_ns, long long& next_ns) {
  bool stepped = false;
  if (phase_ == Phase::AwaitCommand) {
    const unsigned long long k = run_.k;
    if (commands_.find(k) == commands_.end() && now_ns < budget_ns_) {
      next_ns = budget_ns_;
      return false;
    }
    stamps_.deadline_ns = budget_ns_;
    advance(take_command(k));
    stepped = true;
    if (!lifecycle_.running()) return true;
    const unsigned long long overruns = schedule_.overruns();
    tick_ns_ = schedule_.publish_at_ns(run_.k, dds::monotonic_ns());
    phase_ = Phase::AwaitTick;
    if (schedule_.overruns() != overruns && (overruns < 10 || overruns % 100 == 0)) {
      spdlog::warn("plant more than {} periods behind its schedule at sample {}: schedule re-anchored ({} so far)",
                   config_.settings.max_lag_periods, run_.k, schedule_.overruns());
    }
    now_ns = dds::monotonic_ns();
  }
  if (now_ns < tick_ns_) {
    next_ns = tick_ns_;
    return stepped;
  }
  publish_sample();  // sample k is due: the budget of command k runs from now
  next_ns = budget_ns_;
  return true;
}

PlantNode::AppliedCommand PlantNode::applied_command(const aftc_msgs::ForceCommand* cmd) {
  AppliedCommand a;
  a.u = u_held_;
  SafeStateRule::Command status = SafeStateRule::Command::Missing;
  if (cmd) {
    std::array<double, 2> received{cmd->u()[0], cmd->u()[1]};
    if (finite2(received)) {
      if (clamp_command(received, InputLimits{}) && clamped_commands_++ % 1000 == 0) {
        spdlog::warn("command {} beyond the {} N command limit: clamped", run_.k, InputLimits{}.command_limit_n);
      }
      a.u = received;
      status = SafeStateRule::Command::Valid;
    } else {
      ++rejected_inputs_;
      a.late = true;
      status = SafeStateRule::Command::Rejected;
    }
  } else {
    ++late_commands_;
    a.late = true;
    spdlog::debug("command {} late: holding the previous one", run_.k);
  }
  // Controller lost: after `safe_state_periods` periods without a command the actuators go to
  // the safe state, zero force (the passive suspension), until commands come back.
  const SafeStateRule::Verdict safe = safe_state_.update(status);
  a.missing = safe.safe_state;
  if (a.missing) a.u = {0.0, 0.0};
  if (safe.change == SafeStateRule::Change::Entered) {
    spdlog::warn("no command for {} periods: actuators to the safe state (zero force)", safe_state_.missing_streak());
  } else if (safe.change == SafeStateRule::Change::Left) {
    spdlog::info("commands are back: actuators follow the controller again");
  }
  return a;
}

bool PlantNode::advance(const aftc_msgs::ForceCommand* cmd, bool truth_now) {
  const unsigned long long k = run_.k;
  const AppliedCommand a = applied_command(cmd);
  u_held_ = a.u;
  const double t0 = k * period_s_, t1 = (k + 1) * period_s_;
  stamps_.start_ns = dds::monotonic_ns();
  const Status stepped = run_.core->step(a.u, t0, t1);
  stamps_.end_ns = dds::monotonic_ns();
  if (!stepped) {
    // The run cannot go on: it ends, the actuators go to the safe state (zero force) and the
    // health says failed, with the reason and time, until the next run is prepared.
    failure_ = Failure{lifecycle_.run_id(), report_code(stepped), t0, stepped.reason};
    spdlog::error("plant integration failed at t = {} s ({}, code {}); run {} stopped, actuators at zero force", t0,
                  stepped.reason, failure_.code, lifecycle_.run_id());
    u_held_ = {0.0, 0.0};
    lifecycle_.finished();
    end_monitoring();
    return false;
  }
  if (truth_now) publish_truth(k, a, cmd, sample_);  // sample k: the last one published
  pending_truth_ = PendingTruth{k, a};
  run_.k = k + 1;
  rate_.count();
  if (run_.duration_s > 0 && run_.k * period_s_ >= run_.duration_s - 1e-12) {
    spdlog::info("run {} '{}' finished: {} samples, {} late commands", lifecycle_.run_id(), run_.case_name, run_.k,
                 late_commands_);
    lifecycle_.finished();
    end_monitoring();
  }
  return true;
}

void PlantNode::publish_truth(unsigned long long k, const AppliedCommand& a, const aftc_msgs::ForceCommand* cmd,
                              const aftc_msgs::SensorSample& sample_k) {
  dds::to_message(run_.core->truth(), truth_);
  truth_.run_id(lifecycle_.run_id());
  truth_.seq(k);
  truth_.t_s(k * period_s_);
  truth_.y() = sample_k.y();
  truth_.command_late(a.late);
  truth_.command_missing(a.missing);
  truth_.sample_stamp_ns(sample_k.stamp_ns());
  if (cmd) dds::copy_command(*cmd, truth_);     // else the previous command's fields stay: it is the one held
  if (a.missing) dds::clear_controller_part(truth_);  // the safe state applies no controller part at all
  if (!cmd) dds::clear_stage_stamps(truth_);          // no command of this step: no controller stages
  truth_.command_received_ns(stamps_.received_ns);
  truth_.command_deadline_ns(stamps_.deadline_ns);
  truth_.late_command_received_ns(stamps_.late_prev_received_ns);
  truth_.step_start_ns(stamps_.start_ns);
  truth_.step_end_ns(stamps_.end_ns);
  truth_.command_arrivals(arrivals_.count);
  truth_.first_arrival_ns(arrivals_.first_ns);
  truth_.last_arrival_ns(arrivals_.last_ns);
  arrivals_ = Arrivals{};
  if (batch_.truths().empty()) {
    batch_.run_id(truth_.run_id());
    batch_first_ns_ = dds::monotonic_ns();
  }
  batch_.truths().push_back(truth_);
  if (batch_.truths().size() >= dds::text::kTruthBatch) flush_truth();
}

void PlantNode::flush_truth() {
  if (batch_.truths().empty()) return;
  truth_batch_writer_.write(batch_);
  truths_unchecked_ += batch_.truths().size();
  batch_.truths().clear();
}

void PlantNode::autostart() {
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  const long long epoch_ms = std::chrono::duration_cast<std::chrono::milliseconds>(since_epoch).count();
  const unsigned run_id = app::RunLifecycle::live_run_id(epoch_ms);
  // Faults for "the run in progress" sent while the autostart waited for the loop are this run's.
  auto& now = pending_faults_[0];
  auto& mine = pending_faults_[run_id];
  mine.insert(mine.end(), now.begin(), now.end());
  now.clear();
  prepare(run_id, config_.autostart_timing, config_.autostart_duration_s, "autostart");
  start_run(dds::monotonic_ns());
}

bool PlantNode::loop_present() const noexcept {
  const bool controller = links_.command || (command_reader_ && command_reader_->matched() > 0);
  const std::size_t local = links_.sensor ? links_.sensor->readers() : 0;
  return controller && local + static_cast<std::size_t>(std::max(0, sensor_writer_.matched())) >= 2;
}

bool PlantNode::realtime_running() const {
  return lifecycle_.running() && run_.core && lifecycle_.timing() == dds::Timing::Realtime;
}

bool PlantNode::autostart_when_ready(long long now_ns) noexcept {
  if (autostart_since_ns_ == 0) autostart_since_ns_ = now_ns;
  const bool present = loop_present();
  if (present && loop_present_since_ns_ == 0) loop_present_since_ns_ = now_ns;
  // The loop seen from here, then a settling time for the links this node cannot see (observer
  // and controller between themselves).
  const bool settled = present && now_ns - loop_present_since_ns_ >= kAutostartSettleNs;
  if (!settled && now_ns - autostart_since_ns_ < static_cast<long long>(config_.autostart_wait_s * 1e9)) return false;
  if (!present) spdlog::info("autostart after {:.1f} s without the whole loop (controller and observer)", config_.autostart_wait_s);
  autostart_pending_ = false;
  autostart();
  return true;
}

app::PollResult PlantNode::poll(long long now_ns) noexcept {
  app::PollResult r;
  long long step_ns = 0;
  if (autostart_pending_) {
    r.progressed = autostart_when_ready(now_ns);
    if (!r.progressed) step_ns = now_ns + 10000000;  // look again in 10 ms
  }
  r.progressed = take_inputs() || r.progressed;
  if (realtime_running()) {
    r.progressed = step_realtime(now_ns, step_ns) || r.progressed;
  } else {
    truth_deferred_ = false;
    r.progressed = step_lockstep() || r.progressed;
    if (truth_deferred_) step_ns = now_ns + 1000000;  // the recorder catches up: look again in 1 ms
  }
  if (!batch_.truths().empty()) {  // a batch not full: the recorder gets it at the latest after the wait
    const long long wait_ns = lifecycle_.timing() == dds::Timing::Lockstep ? kTruthBatchWaitNs : kRealtimeTruthWaitNs;
    if (!lifecycle_.running() || now_ns - batch_first_ns_ >= wait_ns) {
      flush_truth();
    } else {
      step_ns = step_ns > 0 ? std::min(step_ns, batch_first_ns_ + wait_ns) : batch_first_ns_ + wait_ns;
    }
  }
  publish_health();
  r.next_ns = health_.next_due_ns();
  if (step_ns > 0) r.next_ns = std::min(r.next_ns, step_ns);
  return r;
}

void PlantNode::stopping() noexcept {
  health_.publish_state(dds::HealthState::Stopping, "stopping");
  spdlog::info("stopped cleanly ({} late commands, {} rejected inputs)", late_commands_, rejected_inputs_);
}

int PlantNode::run(const std::atomic<bool>& stop) { return app::run_alone(*this, stop); }

}  // namespace aftc::plant
