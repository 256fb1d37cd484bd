#include "run_lifecycle.hpp"

namespace aftc::app {

RunLifecycle::RunLifecycle(const Options& options) : options_(options) {}

RunDecision RunLifecycle::on_control(const RunRequest& r) {
  RunDecision d;
  if (r.action == static_cast<unsigned char>(dds::RunAction::Stop)) {
    d.stop = true;
    return d;
  }
  if (const dds::Refusal refusal = dds::run_control_refusal(r.action, r.timing, r.duration_s, r.rate_hz, options_.loop_rate_hz)) {
    d.reason = *refusal;
    d.refused = true;
    refuse(r.run_id, d.reason);
    return d;
  }
  refused_run_id_ = 0;
  refusal_reason_.clear();
  const bool held = holds_ && r.run_id == run_id_;
  d.prepare = !held;
  d.start = r.action == static_cast<unsigned char>(dds::RunAction::Start) && !(held && running_);
  return d;
}

SampleRun RunLifecycle::sample_run(unsigned run_id, long long now_ns) const {
  if (holds_ && run_id == run_id_) return SampleRun::Current;
  const bool in_grace = prepared_once_ && now_ns - prepared_ns_ < static_cast<long long>(options_.straggler_grace_s * 1e9);
  return in_grace ? SampleRun::Straggler : SampleRun::Other;
}

void RunLifecycle::prepared(unsigned run_id, dds::Timing timing, long long now_ns) {
  holds_ = true;
  running_ = false;
  run_id_ = run_id;
  timing_ = timing;
  prepared_ns_ = now_ns;
  prepared_once_ = true;
}

void RunLifecycle::joined(unsigned run_id) {
  holds_ = true;
  running_ = false;
  run_id_ = run_id;
  timing_ = dds::Timing::Realtime;
}

void RunLifecycle::started() { running_ = holds_; }
void RunLifecycle::finished() { running_ = false; }

void RunLifecycle::stopped() {
  holds_ = false;
  running_ = false;
}

void RunLifecycle::refuse(unsigned run_id, const std::string& reason) {
  refused_run_id_ = run_id;
  refusal_reason_ = reason;
}

unsigned RunLifecycle::live_run_id(long long epoch_ms) noexcept {
  const long long tenths = epoch_ms / 100;
  return 4000000000u + static_cast<unsigned>(tenths % 290000000);
}

}  // namespace aftc::app
