// aftc-plant: the commands as they reach the plant — one controller per vehicle, the lockstep
// step in the listener, the real-time wait with its budget, and the arrival stamps that the
// round trip, the late commands and the deadline monitoring are counted from.
#include <chrono>
#include <spdlog/spdlog.h>

#include "plant_node.hpp"

namespace aftc::plant {

bool PlantNode::accept_writer(const eprosima::fastrtps::rtps::InstanceHandle_t& writer) {
  // One controller per vehicle: the plant follows the first command writer it hears and refuses
  // any other while the first one is alive (silent for less than 0.5 s) — two command streams
  // are never mixed. The refusal is counted and shown in the health.
  std::lock_guard<std::mutex> lock(writer_mutex_);
  const long long now = dds::monotonic_ns();
  if (!controller_writer_set_ || now - controller_writer_seen_ns_ > 500000000LL) {
    if (controller_writer_set_ && controller_writer_ != writer) spdlog::info("following a new controller");
    controller_writer_ = writer;
    controller_writer_set_ = true;
  }
  if (writer == controller_writer_) {
    controller_writer_seen_ns_ = now;
    return true;
  }
  if (foreign_commands_++ == 0) spdlog::warn("a second controller publishes commands for vehicle {}: refused", config_.vehicle_id);
  foreign_command_ns_ = now;
  return false;
}

void PlantNode::on_command(const aftc_msgs::ForceCommand& c) {
  // Lockstep: the listener steps the plant. Real time: it never waits for the plant's step (only
  // for the inbox lock), and stamps the arrival under that lock, the one the plant's wait checks
  // the budget under: a command stamped within its budget is always found within it.
  if (lockstep_.load(std::memory_order_acquire) && step_lockstep(c, dds::monotonic_ns())) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const long long received = dds::monotonic_ns();
  if (c.run_id() != commands_run_) return;
  note_arrival_locked(c, received);
  if (commands_.size() > 64) commands_.erase(commands_.begin());
  commands_[c.seq()] = ArrivedCommand{c, received};
  cv_.notify_all();
}

bool PlantNode::step_lockstep(const aftc_msgs::ForceCommand& c, long long received_ns) {
  // Lockstep: step right here in the listener, the shortest path from command k to sample k+1.
  std::lock_guard<std::mutex> step_lock(step_mutex_);
  if (!(lifecycle_.running() && run_.core && lifecycle_.timing() == dds::Timing::Lockstep &&
        c.run_id() == lifecycle_.run_id() && c.seq() == run_.k)) {
    return false;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    note_arrival_locked(c, received_ns);
  }
  stamps_ = StepStamps{received_ns, 0, 0, 0, 0};
  // Sample k+1 before truth k: the truth goes to the recorder only, the sample is on the loop's
  // critical path.
  if (advance_locked(&c, false)) {
    const aftc_msgs::SensorSample sample_k = sample_;
    if (lifecycle_.running()) publish_sample();
    publish_truth(pending_truth_.k, pending_truth_.applied, &c, sample_k);
  }
  return true;
}

void PlantNode::note_arrival_locked(const aftc_msgs::ForceCommand& c, long long received_ns) {
  deadlines_.input.arrived(received_ns);
  ++arrivals_.count;
  if (arrivals_.first_ns == 0) arrivals_.first_ns = received_ns;
  arrivals_.last_ns = received_ns;
  if (c.sample_stamp_ns() > 0) round_trip_us_.record((received_ns - c.sample_stamp_ns()) * 1e-3);
  if (c.seq() == late_seq_ && late_received_ns_ == 0) late_received_ns_ = received_ns;
}

void PlantNode::end_monitoring() {
  lockstep_.store(false, std::memory_order_release);
  std::lock_guard<std::mutex> lock(mutex_);
  deadlines_.disarm();
}

bool PlantNode::wait_command(unsigned long long k, long long deadline_ns, ArrivedCommand& out) {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    auto it = commands_.find(k);
    if (it != commands_.end()) {
      out = it->second;
      commands_.erase(commands_.begin(), std::next(it));
      return true;
    }
    if (stop_->load() || run_inbox_ || !fault_inbox_.empty()) return false;
    const long long now = dds::monotonic_ns();
    if (deadline_ns > 0 && now >= deadline_ns) return false;
    const long long wait_ns = deadline_ns > 0 ? deadline_ns - now : 20000000LL;
    cv_.wait_for(lock, std::chrono::nanoseconds(wait_ns));
  }
}

const aftc_msgs::ForceCommand* PlantNode::take_command(unsigned long long k, bool got, const ArrivedCommand& arrived) {
  // Late means: not at the plant when it looked at the end of the budget. The listener stamps
  // every arrival under the lock the wait checks, so a command stamped within its budget is
  // always found. One found with a stamp after the budget came while the plant itself was late
  // (its thread woke up after the budget's end): it applies, and it is the plant's own miss, not
  // the controller's — the recording shows it (command_received_ns > command_deadline_ns). So
  // the round trips over the budget are exactly the late commands plus those (docs/timing.md).
  std::lock_guard<std::mutex> lock(mutex_);
  stamps_.received_ns = got ? arrived.received_ns : 0;
  stamps_.late_prev_received_ns = k > 0 && late_seq_ == k - 1 ? late_received_ns_ : 0;
  if (!got) {
    late_seq_ = k;
    late_received_ns_ = 0;  // the listener stamps it if it comes
  }
  return got ? &arrived.command : nullptr;
}

}  // namespace aftc::plant
