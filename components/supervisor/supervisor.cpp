#include "supervisor.hpp"

#include <cstdio>
#include <sstream>
#include <thread>

#include "../common/process.hpp"
#include "aftc/dds/convert.hpp"

namespace aftc::supervisor {

SupervisorLink::SupervisorLink(dds::Participant& p, unsigned vehicle_id, const LinkOptions& options)
    : vehicle_id_(vehicle_id) {
  fault_writer_ = std::make_unique<dds::Writer<aftc_msgs::FaultCommand, aftc_msgs::FaultCommandPubSubType>>(
      p, dds::topic::kFaultCommand, "fault_command_writer", 0, vehicle_id);
  mode_writer_ = std::make_unique<dds::Writer<aftc_msgs::ModeCommand, aftc_msgs::ModeCommandPubSubType>>(
      p, dds::topic::kModeCommand, "state_command_writer", 0, vehicle_id);
  run_writer_ = std::make_unique<dds::Writer<aftc_msgs::RunControl, aftc_msgs::RunControlPubSubType>>(
      p, dds::topic::kRunControl, "state_command_writer", 0, vehicle_id);
  health_reader_ = std::make_unique<dds::Reader<aftc_msgs::ComponentHealth, aftc_msgs::ComponentHealthPubSubType>>(
      p, dds::topic::kHealth, "health_reader", [this](const aftc_msgs::ComponentHealth& h) {
        if (h.vehicle_id() != vehicle_id_) return;
        std::lock_guard<std::mutex> lock(mutex_);
        health_[std::string(h.component_name())] = HealthEntry{h, dds::monotonic_ns()};
        cv_.notify_all();
      },
      0, vehicle_id_);
  if (options.record_truth) {
    // The truth of every step, in batches (the plant's truth_batch).
    truth_batch_reader_ = std::make_unique<dds::Reader<aftc_msgs::PlantTruthBatch, aftc_msgs::PlantTruthBatchPubSubType>>(
        p, dds::topic::kTruthBatch, "truth_batch_reader", [this](const aftc_msgs::PlantTruthBatch& b) {
          if (b.vehicle_id() != vehicle_id_) return;
          std::lock_guard<std::mutex> lock(mutex_);
          if (!recording_ || b.run_id() != recording_run_) return;
          for (const auto& t : b.truths()) {
            if (t.seq() < handed_out_below_) continue;  // a repeat of one already recorded
            if (truth_.emplace(t.seq(), t).second) ++received_;
          }
          last_progress_ns_ = dds::monotonic_ns();
          cv_.notify_all();
        },
        0, vehicle_id_);
  }
  if (options.keep_fault_state) {
    fault_reader_ = std::make_unique<dds::Reader<aftc_msgs::FaultCommand, aftc_msgs::FaultCommandPubSubType>>(
        p, dds::topic::kFaultCommand, "fault_command_reader", [this](const aftc_msgs::FaultCommand& c) {
          if (c.vehicle_id() != vehicle_id_ || c.run_id() != 0) return;
          // Our own republished copies come back here too (intraprocess): each id once. The
          // write happens later on the supervisor's thread, never inside this listener.
          std::lock_guard<std::mutex> lock(mutex_);
          if (fault_ids_seen_.insert(std::string(c.id())).second) pending_republish_.push_back(c);
        },
        0, vehicle_id_);
  }
}

void SupervisorLink::republish_fault_state() {
  std::vector<aftc_msgs::FaultCommand> pending;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending.swap(pending_republish_);
  }
  for (auto& c : pending) fault_writer_->write(c);
}

SupervisorLink::~SupervisorLink() {
  health_reader_.reset();
  truth_batch_reader_.reset();
  fault_reader_.reset();
}

std::map<std::string, HealthEntry> SupervisorLink::health() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return health_;
}

bool SupervisorLink::alive(const std::string& component, double alive_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = health_.find(component);
  if (it == health_.end()) return false;
  const auto state = static_cast<dds::HealthState>(it->second.msg.state());
  return state != dds::HealthState::Stopping && dds::monotonic_ns() - it->second.received_ns < alive_s * 1e9;
}

std::vector<std::string> SupervisorLink::wait_alive(const std::vector<std::string>& names, double timeout_s) const {
  const long long end = dds::monotonic_ns() + static_cast<long long>(timeout_s * 1e9);
  while (true) {
    std::vector<std::string> missing;
    for (const auto& n : names) if (!alive(n)) missing.push_back(n);
    if (missing.empty() || dds::monotonic_ns() > end || app::stop_requested()) return missing;
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, std::chrono::milliseconds(50));
  }
}

bool SupervisorLink::wait_health(const std::string& component,
                                 const std::function<bool(const aftc_msgs::ComponentHealth&)>& pred,
                                 double timeout_s) const {
  const long long end = dds::monotonic_ns() + static_cast<long long>(timeout_s * 1e9);
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    auto it = health_.find(component);
    if (it != health_.end() && pred(it->second.msg)) return true;
    if (dds::monotonic_ns() > end || app::stop_requested()) return false;
    cv_.wait_for(lock, std::chrono::milliseconds(50));
  }
}

void SupervisorLink::start_recording(unsigned run_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  recording_ = true;
  recording_run_ = run_id;
  truth_.clear();
  handed_out_below_ = 0;
  received_ = 0;
  last_progress_ns_ = dds::monotonic_ns();
}

std::size_t SupervisorLink::recorded() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return received_;
}

bool SupervisorLink::poll_contiguous(unsigned long long& next, double wait_s, double stall_timeout_s,
                                     std::vector<aftc_msgs::PlantTruth>& out) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, std::chrono::duration<double>(wait_s), [&] { return truth_.count(next) > 0; });
  constexpr unsigned long long kLostAfter = 2000;  // samples: 2 s at 1 kHz, half the writer's history
  auto it = truth_.lower_bound(next);
  for (; it != truth_.end(); ++it) {
    if (it->first != next) {
      if (truth_.rbegin()->first - next < kLostAfter) break;  // may still come
      next = it->first;
    }
    out.push_back(std::move(it->second));
    ++next;
  }
  truth_.erase(truth_.begin(), it);
  handed_out_below_ = std::max(handed_out_below_, next);
  if (app::stop_requested()) return false;
  return dds::monotonic_ns() - last_progress_ns_ <= stall_timeout_s * 1e9;
}

void SupervisorLink::stop_recording() {
  std::lock_guard<std::mutex> lock(mutex_);
  recording_ = false;
  truth_.clear();
}

unsigned long long SupervisorLink::truth_deadline_missed() const {
  return truth_batch_reader_ ? truth_batch_reader_->deadline_missed() : 0;
}

namespace {
const char* kind_name(unsigned char kind) {
  return kind <= 3 ? to_string(static_cast<IsolatedKind>(kind)) : "?";
}

/// "front none, rear stuck 88 N (12 limited)": the controller's isolation per actuator and the
/// commands the actuator's limits clipped.
std::string isolation_text(const aftc_msgs::ComponentHealth& h) {
  std::string text;
  for (int i = 0; i < 2; ++i) {
    char part[64];
    const unsigned char kind = h.isolated_kind()[i];
    std::snprintf(part, sizeof part, "%s %s", i == 0 ? "front" : ", rear", kind_name(kind));
    text += part;
    if (kind == static_cast<unsigned char>(IsolatedKind::Loss)) {
      std::snprintf(part, sizeof part, " %.2f", h.effectiveness()[i]);
      text += part;
    } else if (kind == static_cast<unsigned char>(IsolatedKind::Stuck)) {
      std::snprintf(part, sizeof part, " %.0f N", h.stuck_force()[i]);
      text += part;
    }
    if (h.limited_commands()[i] > 0) {
      std::snprintf(part, sizeof part, " (%llu limited)", static_cast<unsigned long long>(h.limited_commands()[i]));
      text += part;
    }
  }
  return text;
}

const char* preview_name(unsigned char state) {
  return state <= 7 ? to_string(static_cast<PreviewState>(state)) : "?";
}

/// "preview active, confidence 0.99, 72.0 km/h (measured 71.8)": the wheelbase preview's state.
std::string preview_text(const aftc_msgs::ComponentHealth& h) {
  char text[128];
  std::snprintf(text, sizeof text, "preview %s, confidence %.2f, %.1f km/h", preview_name(h.preview_state()),
                h.preview_confidence(), 3.6 * h.speed_believed());
  std::string out = text;
  if (h.speed_measured() > 0) {
    std::snprintf(text, sizeof text, " (measured %.1f)", 3.6 * h.speed_measured());
    out += text;
  }
  return out;
}

nlohmann::ordered_json preview_json(const aftc_msgs::ComponentHealth& h) {
  return {{"state", preview_name(h.preview_state())}, {"confidence", h.preview_confidence()},
          {"speed_believed_m_s", h.speed_believed()}, {"speed_measured_m_s", h.speed_measured()}};
}

nlohmann::ordered_json isolation_json(const aftc_msgs::ComponentHealth& h) {
  nlohmann::ordered_json j;
  for (int i = 0; i < 2; ++i) {
    j[i == 0 ? "front" : "rear"] = {{"kind", kind_name(h.isolated_kind()[i])},
                                    {"effectiveness", h.effectiveness()[i]},
                                    {"stuck_force_n", h.stuck_force()[i]},
                                    {"since_s", h.isolated_since_s()[i]},
                                    {"limited_commands", h.limited_commands()[i]}};
  }
  return j;
}
}  // namespace

std::string status_table(const SupervisorLink& link, double alive_s) {
  const auto health = link.health();
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "%-11s %-5s %-16s %7s %-7s %-9s %8s %11s %7s %6s %17s  %s\n", "component", "alive",
                "host", "pid", "secured", "state", "rate Hz", "dl miss r/w", "late", "bad in", "latency p50/p99us", "detail");
  out << line;
  const long long now = dds::monotonic_ns();
  for (const std::string name : {"plant", "observer", "controller"}) {
    auto it = health.find(name);
    if (it == health.end()) {
      std::snprintf(line, sizeof line, "%-11s %-5s %s\n", name.c_str(), "NO", "(never heard)");
      out << line;
      continue;
    }
    const auto& h = it->second.msg;
    const double age = (now - it->second.received_ns) * 1e-9;
    const bool alive = link.alive(name, alive_s);
    char dl[32], lat[40];
    if (h.deadline_monitored()) {
      std::snprintf(dl, sizeof dl, "%llu/%llu", static_cast<unsigned long long>(h.deadline_missed_reader()),
                    static_cast<unsigned long long>(h.deadline_missed_writer()));
    } else {
      std::snprintf(dl, sizeof dl, "n/a");  // lockstep, or no run: no real-time deadline
    }
    std::snprintf(lat, sizeof lat, "%.0f/%.0f", h.latency_p50_us(), h.latency_p99_us());
    std::snprintf(line, sizeof line, "%-11s %-5s %-16.16s %7d %-7s %-9s %8.1f %11s %7llu %6llu %17s  %s%s\n", name.c_str(),
                  alive ? "yes" : "NO", std::string(h.host()).c_str(), h.pid(), h.security_subject().size() == 0 ? "no" : "yes",
                  dds::to_string(static_cast<dds::HealthState>(h.state())), h.loop_rate_hz(), dl,
                  static_cast<unsigned long long>(h.late_commands()), static_cast<unsigned long long>(h.rejected_inputs()),
                  lat, std::string(h.detail()).c_str(),
                  alive ? "" : (" (last heard " + std::to_string(age).substr(0, 5) + " s ago)").c_str());
    out << line;
  }
  auto plant = health.find("plant");
  auto obs = health.find("observer");
  auto ctl = health.find("controller");
  out << "vehicle " << link.vehicle_id() << ": ";
  if (plant != health.end()) {
    const auto& h = plant->second.msg;
    std::snprintf(line, sizeof line, "fault %+.1f N / %+.1f N (front/rear)", h.fault_n()[0], h.fault_n()[1]);
    out << line;
    if (!std::string(h.last_fault_command_id()).empty()) {
      out << ", last fault command '" << std::string(h.last_fault_command_id()) << "' "
          << (h.last_fault_command_accepted() ? "accepted" : "REJECTED: " + std::string(h.last_fault_command_reason()));
    }
  } else {
    out << "fault ?";
  }
  if (obs != health.end()) {
    std::snprintf(line, sizeof line, "; f_hat %+.3f / %+.3f units", obs->second.msg.f_hat()[0], obs->second.msg.f_hat()[1]);
    out << line;
  }
  if (ctl != health.end()) {
    ControllerType t = ControllerType::II;
    CompensationMode m = CompensationMode::Auto;
    dds::from_wire(ctl->second.msg.controller_type(), t);
    dds::from_wire(ctl->second.msg.compensation_mode(), m);
    out << "; controller " << to_string(t) << ", compensation " << to_string(m) << " ("
        << (ctl->second.msg.compensation_on() ? "ON" : "off") << "), isolation " << isolation_text(ctl->second.msg);
    if (ctl->second.msg.preview_state() != 0 || ctl->second.msg.speed_believed() > 0) out << "; " << preview_text(ctl->second.msg);
  }
  out << "\n";
  return out.str();
}

nlohmann::ordered_json status_json(const SupervisorLink& link, double alive_s) {
  nlohmann::ordered_json j;
  j["vehicle_id"] = link.vehicle_id();
  const long long now = dds::monotonic_ns();
  for (const auto& [name, e] : link.health()) {
    const auto& h = e.msg;
    j["components"][name] = {
        {"alive", link.alive(name, alive_s)},
        {"age_s", (now - e.received_ns) * 1e-9},
        {"host", std::string(h.host())},
        {"pid", h.pid()},
        {"security_subject", std::string(h.security_subject())},
        {"unmatched_readers", h.unmatched_readers()},
        {"state", dds::to_string(static_cast<dds::HealthState>(h.state()))},
        {"detail", std::string(h.detail())},
        {"run_id", h.run_id()},
        {"seq", h.seq()},
        {"loop_rate_hz", h.loop_rate_hz()},
        {"deadline_monitored", h.deadline_monitored()},
        {"deadline_missed_reader", h.deadline_missed_reader()},
        {"deadline_missed_writer", h.deadline_missed_writer()},
        {"deadline_ms", h.deadline_ms()},
        {"longest_gap_ms", h.longest_gap_ms()},
        {"late_commands", h.late_commands()},
        {"rejected_inputs", h.rejected_inputs()},
        {"callback_errors", h.callback_errors()},
        {"late_samples", h.late_samples()},
        {"schedule_overruns", h.schedule_overruns()},
        {"latency_us", {{"p50", h.latency_p50_us()}, {"p99", h.latency_p99_us()}, {"p999", h.latency_p999_us()},
                        {"max", h.latency_max_us()}}},
        {"fault_commands_received", h.fault_commands_received()},
        {"last_fault_command", {{"id", std::string(h.last_fault_command_id())},
                                {"accepted", h.last_fault_command_accepted()},
                                {"reason", std::string(h.last_fault_command_reason())}}},
        {"fault_n", {h.fault_n()[0], h.fault_n()[1]}},
        {"f_hat", {h.f_hat()[0], h.f_hat()[1]}},
        {"compensation_on", h.compensation_on()},
        {"controller_type", h.controller_type()},
        {"compensation_mode", h.compensation_mode()},
        {"refused_run", {{"run_id", h.refused_run_id()}, {"reason", std::string(h.refusal_reason())}}},
        {"failed_run", {{"run_id", h.failed_run_id()}, {"code", h.failure_code()}, {"t_s", h.failure_t_s()}}}};
    if (name == "controller") {
      j["components"][name]["isolation"] = isolation_json(h);
      j["components"][name]["preview"] = preview_json(h);
    }
  }
  return j;
}

void deliver_before_exit(SupervisorLink& link) {
  constexpr double kTimeoutS = 5.0;
  if (!link.delivered(kTimeoutS)) {
    std::fprintf(stderr, "aftc-supervisor: a command sent was not acknowledged by every reader within %.0f s\n", kTimeoutS);
  }
}

ModeOutcome send_mode(SupervisorLink& link, unsigned vehicle_id, const std::string& controller,
                      const std::string& compensation, const std::string& id, double timeout_s,
                      const PreviewRequest& preview) {
  ModeOutcome m;
  const auto current = link.health().at("controller").msg;
  dds::from_wire(current.controller_type(), m.controller);
  dds::from_wire(current.compensation_mode(), m.compensation);
  if (const auto parsed = parse_controller_type(controller)) m.controller = *parsed;
  if (const auto parsed = parse_compensation_mode(compensation)) m.compensation = *parsed;
  aftc_msgs::ModeCommand cmd;
  cmd.vehicle_id(vehicle_id);
  cmd.id(id);
  cmd.controller_type(dds::to_wire(m.controller));
  cmd.compensation_mode(dds::to_wire(m.compensation));
  cmd.speed_m_s(preview.speed_m_s);
  cmd.preview(static_cast<unsigned char>(preview.preview));
  link.send(cmd);
  m.taken = link.wait_health("controller", [&](const aftc_msgs::ComponentHealth& h) {
    const bool speed = !(preview.speed_m_s > 0) || h.speed_believed() == preview.speed_m_s;
    return speed && h.controller_type() == dds::to_wire(m.controller) && h.compensation_mode() == dds::to_wire(m.compensation);
  }, timeout_s);
  return m;
}

}  // namespace aftc::supervisor
