// aftc-plant: the commands as they reach the plant — one controller per vehicle, the lockstep
// step, the real-time budget, and the arrival stamps that the round trip, the late commands and
// the deadline monitoring are counted from.
#include <spdlog/spdlog.h>

#include "plant_node.hpp"

namespace aftc::plant {

bool PlantNode::accept_writer(const eprosima::fastrtps::rtps::InstanceHandle_t& writer, long long now) {
  // One controller per vehicle: the plant follows the first command writer it hears and refuses
  // any other while the first one is alive (silent for less than 0.5 s) — two command streams
  // are never mixed. The refusal is counted and shown in the health.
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

void PlantNode::on_command(const aftc_msgs::ForceCommand& c, long long received_ns) {
  // Stamped when taken (or handed over): a command stamped within its budget is found within it.
  if (c.run_id() != commands_run_) return;
  note_arrival(c, received_ns);
  if (commands_.size() > 64) commands_.erase(commands_.begin());
  commands_[c.seq()] = ArrivedCommand{c, received_ns};
}

bool PlantNode::truth_backlog_ok() {
  // Lockstep runs as fast as the loop can, faster than a recorder may take the truth: every
  // kTruthCheck truths the plant goes on only once the recorder has acknowledged all it was sent
  // (the writer keeps 128 batches, 4096 steps), so the recording never loses a step. The wait is
  // short; the step is tried again at the next poll (the runner's other work goes on).
  if (truths_unchecked_ < kTruthCheck) return true;
  if (!truth_batch_writer_.wait_acknowledged(0.002)) {
    ++truth_waits_;
    return false;
  }
  truths_unchecked_ = 0;
  return true;
}

bool PlantNode::step_lockstep() {
  // Lockstep: step k as soon as command k is here, the shortest path from command k to sample k+1.
  bool stepped = false;
  while (lifecycle_.running() && run_.core && lifecycle_.timing() == dds::Timing::Lockstep) {
    auto it = commands_.find(run_.k);
    if (it == commands_.end()) break;
    if (!truth_backlog_ok()) {
      truth_deferred_ = true;
      break;
    }
    const ArrivedCommand arrived = it->second;
    commands_.erase(commands_.begin(), std::next(it));
    stamps_ = StepStamps{arrived.received_ns, 0, 0, 0, 0};
    stepped = true;
    // Sample k+1 before truth k: the truth goes to the recorder only, the sample is on the loop's
    // critical path.
    if (!advance(&arrived.command, false)) break;
    const aftc_msgs::SensorSample sample_k = sample_;
    if (lifecycle_.running()) publish_sample();
    publish_truth(pending_truth_.k, pending_truth_.applied, &arrived.command, sample_k);
    if (!lifecycle_.running()) flush_truth();  // the run's last step
  }
  return stepped;
}

void PlantNode::note_arrival(const aftc_msgs::ForceCommand& c, long long received_ns) {
  deadlines_.input.arrived(received_ns);
  ++arrivals_.count;
  if (arrivals_.first_ns == 0) arrivals_.first_ns = received_ns;
  arrivals_.last_ns = received_ns;
  if (c.sample_stamp_ns() > 0) round_trip_us_.record((received_ns - c.sample_stamp_ns()) * 1e-3);
  if (c.seq() == late_seq_ && late_received_ns_ == 0) late_received_ns_ = received_ns;
}

void PlantNode::end_monitoring() { deadlines_.disarm(); }

const aftc_msgs::ForceCommand* PlantNode::take_command(unsigned long long k) {
  // Late means: not at the plant when it looked at the end of the budget. Every command is
  // stamped when it is taken, before the plant looks, so a command stamped within its budget is
  // always found. One found with a stamp after the budget came while the plant itself was late
  // (its thread woke up after the budget's end): it applies, and it is the plant's own miss, not
  // the controller's — the recording shows it (command_received_ns > command_deadline_ns). So
  // the round trips over the budget are exactly the late commands plus those (docs/timing.md).
  auto it = commands_.find(k);
  const bool got = it != commands_.end();
  stamps_.received_ns = got ? it->second.received_ns : 0;
  stamps_.late_prev_received_ns = k > 0 && late_seq_ == k - 1 ? late_received_ns_ : 0;
  if (!got) {
    late_seq_ = k;
    late_received_ns_ = 0;  // stamped if it comes
    return nullptr;
  }
  taken_ = it->second.command;
  commands_.erase(commands_.begin(), std::next(it));
  return &taken_;
}

}  // namespace aftc::plant
