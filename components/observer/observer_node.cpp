#include "observer_node.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "../common/process.hpp"
#include "aftc/dds/convert.hpp"
#include "aftc/runtime/input_checks.hpp"

namespace aftc::observer {

ObserverNode::ObserverNode(const ObserverNodeConfig& config, const LoopGains& design, dds::Participant& p,
                           const app::LocalLinks& links)
    : config_(config),
      core_(design, config.rate_hz),
      diagnosis_(config.diagnosis, config.rate_hz),
      plant_silence_(config.rate_hz),
      estimate_writer_(p, dds::topic::kEstimate, "periodic_writer", config.rate_hz, config.vehicle_id),
      health_(p, config.vehicle_id, "observer"),
      links_(links),
      lifecycle_(app::RunLifecycle::Options{config.rate_hz}) {
  using dds::Polled;
  estimate_.vehicle_id(config.vehicle_id);
  sensor_reader_ = app::loop_input<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType>(
      links_.sensor, p, dds::topic::kSensor, config.rate_hz, config.vehicle_id,
      [this](const aftc_msgs::SensorSample& s, long long now) { on_sample(s, now); });
  // Handed over: the stream of the same loop rate as the estimates.
  sensor_deadline_ms_ = (sensor_reader_ ? sensor_reader_->info() : estimate_writer_.info()).deadline_ms;
  command_reader_ = app::loop_input<aftc_msgs::ForceCommand, aftc_msgs::ForceCommandPubSubType>(
      links_.command, p, dds::topic::kCommand, config.rate_hz, config.vehicle_id,
      [this](const aftc_msgs::ForceCommand& c, long long) { on_command(c); });
  run_reader_ = std::make_unique<dds::Reader<aftc_msgs::RunControl, aftc_msgs::RunControlPubSubType>>(
      Polled{}, p, dds::topic::kRunControl, "state_command_reader", 0, config.vehicle_id);
  spdlog::info("estimate deadline {:.1f} ms ({})", estimate_writer_.info().deadline_ms,
               estimate_writer_.info().deadline_derived ? "derived from the rate" : "from the profile");
}

void ObserverNode::attach(app::Runner& runner) {
  rate_.restart(dds::monotonic_ns());
  if (sensor_reader_) runner.watch(*sensor_reader_);
  if (command_reader_) runner.watch(*command_reader_);
  runner.watch(*run_reader_);
  runner.add(*this);
}

void ObserverNode::on_command(const aftc_msgs::ForceCommand& c) {
  if (c.vehicle_id() != config_.vehicle_id || c.run_id() != lifecycle_.run_id()) return;
  if (commands_.size() > 256) commands_.erase(commands_.begin());
  commands_[c.seq()] = c;
}

bool ObserverNode::take_inputs() {
  std::size_t n = 0;
  std::optional<aftc_msgs::RunControl> control;  // the latest for this vehicle
  n += run_reader_->take([&](const aftc_msgs::RunControl& c, const auto&) { if (c.vehicle_id() == config_.vehicle_id) control = c; }, run_in_);
  const bool controlled = control && on_run_control(*control);
  if (command_reader_) n += command_reader_->take([&](const aftc_msgs::ForceCommand& c, const auto&) { on_command(c); }, command_in_);
  if (sensor_reader_) {
    n += sensor_reader_->take([&](const aftc_msgs::SensorSample& s, const auto&) { on_sample(s, dds::monotonic_ns()); }, sample_in_);
  }
  if (!controlled && other_run_seen()) {
    reset_for_run(latest_sample_run_, RunEntry::Joined);  // start from the next sample that arrives (state zero there)
    spdlog::info("joined run {} (realtime)", lifecycle_.run_id());
  }
  return n > 0;
}

void ObserverNode::on_sample(const aftc_msgs::SensorSample& s, long long received_ns) {
  if (s.vehicle_id() != config_.vehicle_id) return;  // another vehicle on the same domain
  const app::SampleRun run = lifecycle_.sample_run(s.run_id(), received_ns);
  if (run != app::SampleRun::Current) {
    // Another run: joined by the loop, unless it is a straggler of the run just left.
    if (run == app::SampleRun::Other) {
      latest_sample_run_ = s.run_id();
      sample_run_seen_ = true;
    }
    return;
  }
  if (next_k_ == kUnaligned) next_k_ = s.seq();  // joined a running run: start here
  deadlines_.input.arrived(received_ns);
  samples_.erase(samples_.begin(), samples_.lower_bound(next_k_));  // nothing older is needed
  if (samples_.size() > 256) samples_.erase(samples_.begin());     // then lost_samples resolves it
  if (s.seq() < next_k_ || samples_.count(s.seq())) {
    ++rejected_inputs_;  // duplicated or out of order: the first one counts
    reject_log_.log(s.seq(), "duplicated or out-of-order sequence number");
    return;
  }
  samples_[s.seq()] = s;
}

void ObserverNode::reset_for_run(unsigned run_id, RunEntry entry, dds::Timing timing) {
  core_.reset();
  diagnosis_.reset();
  last_sample_ns_ = 0;  // silence counts from the first sample of this run
  plant_silence_.set_realtime(entry == RunEntry::Joined || timing == dds::Timing::Realtime);
  run_ended_ = false;
  if (entry == RunEntry::Prepared) {
    lifecycle_.prepared(run_id, timing, dds::monotonic_ns());
  } else {
    lifecycle_.joined(run_id);
  }
  latest_sample_run_ = run_id;
  sample_run_seen_ = false;
  run_samples_ = 0;  // joined: a live run, until stopped
  if (timing == dds::Timing::Realtime) {
    deadlines_.arm(sensor_deadline_ms_, estimate_writer_.info().deadline_ms);
  } else {
    deadlines_.not_applicable();  // a lockstep step has no deadline
  }
  next_k_ = entry == RunEntry::Prepared ? 0 : kUnaligned;
  u_prev_ = {0, 0};
  have_u_used_ = false;
  for (auto it = samples_.begin(); it != samples_.end();) it = it->second.run_id() != run_id ? samples_.erase(it) : std::next(it);
  commands_.clear();
}

bool ObserverNode::drain() {
  bool estimated = false;
  while (lifecycle_.holds_run() && next_k_ != kUnaligned) {
    auto s = samples_.find(next_k_);
    if (s == samples_.end()) {
      if (!resolve_lost_samples()) break;
      continue;
    }
    auto c = commands_.find(next_k_);
    std::array<double, 2> u = u_prev_;
    if (c != commands_.end()) {
      u = {c->second.u()[0], c->second.u()[1]};
    } else if (samples_.upper_bound(next_k_ + 1) != samples_.end()) {
      ++held_commands_;  // realtime: command k never came (a sample two or more ahead is here): the plant held u_{k-1}
    } else {
      break;  // wait for command k
    }
    const aftc_msgs::SensorSample sample = s->second;
    inputs_ns_ = dds::monotonic_ns();  // sample and command k are here: the estimate k+1 begins
    samples_.erase(samples_.begin(), std::next(s));
    if (c != commands_.end()) commands_.erase(commands_.begin(), std::next(c));
    next_k_ = sample.seq() + 1;
    // The plant tells what it really applied over the previous step: if a late command was
    // replaced by the held one, correct the state (exact, the observer is linear in u).
    const std::array<double, 2> applied{sample.u_applied_prev()[0], sample.u_applied_prev()[1]};
    if (have_u_used_ && sample.stamp_ns() != kBridgedStamp && applied != u_used_) {
      core_.correct_last_input(u_used_, applied);
      ++corrections_;
    }
    std::array<double, 4> y{};
    for (int i = 0; i < 4; ++i) y[i] = sample.y()[i];
    if (sample.stamp_ns() == kBridgedStamp) {
      y = core_.predicted_measurement();  // a lost sample: the observer's own prediction
    } else if (const Status checked = check_measurement(y, InputLimits{}); !checked) {
      // Rule: a rejected measurement is replaced by the observer's own prediction (no correction
      // from it), so that the observer keeps its time base.
      y = core_.predicted_measurement();
      ++rejected_inputs_;
      reject_log_.log(sample.seq(), checked.reason);
    }
    ObserverOutput out;
    if (!core_.step(y, u, out)) {
      ++rejected_inputs_;
      spdlog::warn("sample {} rejected (non-finite value)", sample.seq());
      continue;
    }
    u_prev_ = u;
    u_used_ = u;
    have_u_used_ = true;
    const bool detected = diagnosis_.update(std::max(std::abs(out.f_hat[0]), std::abs(out.f_hat[1])));
    publish_estimate(sample, out, detected);
    estimated = true;
  }
  return estimated;
}

void ObserverNode::publish_estimate(const aftc_msgs::SensorSample& sample, const ObserverOutput& out, bool detected) {
  estimate_.run_id(sample.run_id());
  estimate_.seq(sample.seq() + 1);
  estimate_.t_s(sample.t_s() + core_.sample_time_s());
  dds::to_message(out, estimate_);
  estimate_.detected(detected);
  estimate_.inputs_ns(inputs_ns_);
  estimate_.stamp_ns(dds::monotonic_ns());
  app::publish_loop_message(estimate_writer_, links_.estimate, estimate_);
  deadlines_.output.arrived(estimate_.stamp_ns());
  if (run_samples_ > 0 && sample.seq() + 1 >= run_samples_) {  // the run's last sample: its streams end here
    deadlines_.disarm();
    run_ended_ = true;
  }
  last_sample_ns_ = dds::monotonic_ns();
  plant_silence_.sample_handled();
  ++processed_;
  rate_.count();
}

bool ObserverNode::resolve_lost_samples() {
  // The plant publishes in order on a reliable topic: when samples 3 or more ahead of the one
  // awaited are here, the awaited ones are lost (the observer was frozen or starved for longer
  // than the reader history holds). Without this the observer would wait for them forever.
  const auto later = samples_.upper_bound(next_k_);
  if (later == samples_.end() || samples_.rbegin()->first < next_k_ + 3) return false;
  const unsigned long long first = later->first;
  lost_samples_ += first - next_k_;
  if (first - next_k_ > static_cast<unsigned long long>(config_.settings.max_bridged_samples)) {
    // Too many to bridge: the estimate restarts from zero at the first sample here (the
    // controller has seen the estimates go stale and waits for them to settle again).
    spdlog::warn("samples {}..{} lost (observer frozen or starved): estimates restart from zero at sample {}",
                 next_k_, first - 1, first);
    core_.reset();
    diagnosis_.reset();
    u_prev_ = {0, 0};
    have_u_used_ = false;
    commands_.erase(commands_.begin(), commands_.lower_bound(first));
    next_k_ = first;
    return true;
  }
  // A few lost: bridge each with the observer's own prediction (as for a rejected measurement)
  // and the command of that step if it came (else the held one).
  aftc_msgs::SensorSample bridged = later->second;
  for (unsigned long long k = next_k_; k < first; ++k) {
    bridged.seq(k);
    bridged.t_s(later->second.t_s() - static_cast<double>(first - k) * core_.sample_time_s());
    bridged.stamp_ns(kBridgedStamp);  // its measurement is replaced by the prediction, its input never corrected
    samples_[k] = bridged;
  }
  return true;
}

bool ObserverNode::on_run_control(const aftc_msgs::RunControl& c) {
  const app::RunDecision d = app::decide_run_control(lifecycle_, c);
  if (d.refused) return false;  // it carries on as it was
  if (d.stop) deadlines_.disarm();  // the samples end with the run: no deadline after it
  if (d.prepare) {
    reset_for_run(c.run_id(), RunEntry::Prepared, dds::timing_of(c.timing()));
    run_samples_ = c.duration_s() > 0 ? static_cast<unsigned long long>(std::llround(c.duration_s() * config_.rate_hz)) : 0;
    spdlog::info("run {} '{}' prepared", c.run_id(), std::string(c.case_name()));
  }
  return true;  // a Stop changes nothing here: the observer acts only on samples
}

bool ObserverNode::other_run_seen() const {
  return sample_run_seen_ && (!lifecycle_.holds_run() || latest_sample_run_ != lifecycle_.run_id());
}

void ObserverNode::publish_health() {
  const long long now = dds::monotonic_ns();
  const bool holds = lifecycle_.holds_run();
  const bool plant_silent = holds && !run_ended_ && plant_silence_.update(now, last_sample_ns_,
                                                           next_k_ == kUnaligned || next_k_ == 0 ? 0 : next_k_ - 1,
                                                           "no estimates");
  const std::string run = "run " + std::to_string(lifecycle_.run_id());
  health_.set_state(!holds ? dds::HealthState::Ready : plant_silent ? dds::HealthState::Degraded : dds::HealthState::Running,
                    !holds              ? std::string("waiting for samples")
                    : plant_silent      ? plant_silence_.detail()
                    : lost_samples_ > 0 ? run + " (" + std::to_string(lost_samples_) + " samples lost and bridged or restarted)"
                                        : run);
  auto& h = health_.message();
  app::report_run(lifecycle_, h);
  h.seq(next_k_);
  h.loop_rate_hz(rate_.close(now).value_or(0.0));
  deadlines_.report(now, h);
  h.rejected_inputs(rejected_inputs_);
  h.late_commands(held_commands_);
  h.f_hat() = {estimate_.f_hat()[0], estimate_.f_hat()[1]};
  h.compensation_on(estimate_.detected());
  health_.publish();
}

app::PollResult ObserverNode::poll(long long now_ns) noexcept {  // each input is stamped when taken
  app::PollResult r;
  r.progressed = take_inputs();
  r.progressed = drain() || r.progressed;
  // A silent plant is declared (health published) the moment its bound passes.
  const bool watch = lifecycle_.holds_run() && !run_ended_;
  if (health_.due() || (watch && plant_silence_.declare_due(now_ns, last_sample_ns_))) publish_health();
  r.next_ns = watch ? plant_silence_.wake_ns(health_.next_due_ns(), last_sample_ns_) : health_.next_due_ns();
  return r;
}

void ObserverNode::stopping() noexcept {
  health_.publish_state(dds::HealthState::Stopping, "stopping");
  spdlog::info("stopped cleanly ({} estimates, {} held commands, {} input corrections, {} rejected inputs, {} lost samples)",
               processed_, held_commands_, corrections_, rejected_inputs_, lost_samples_);
}

int ObserverNode::run(const std::atomic<bool>& stop) { return app::run_alone(*this, stop); }

}  // namespace aftc::observer
