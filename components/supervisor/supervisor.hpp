// aftc-supervisor: the operator's CLI and monitor.
//
// Topics in : health (ComponentHealth of every component), truth_batch (PlantTruthBatch: the
//             truth of every step with the command it applied, in batches) while recording a
//             run, fault_command (to keep the fault state)
// Topics out: fault_command (FaultCommand), mode_command (ModeCommand), run_control (RunControl)
// Units     : as in the messages: forces N, fault estimates in fault units (x M = N), times s,
//             latencies us; recorded CSVs in SI units (README, "CSV columns").
// Rates     : health 10 Hz per component; status/watch tables at 1 Hz; a run records one truth
//             sample per loop period.
#pragma once

#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <nlohmann/json.hpp>
#include <vector>

#include "aftc/dds/endpoint.hpp"
#include "aftc/dds/topics.hpp"
#include "aftc/runtime/controller_core.hpp"
#include "aftc/runtime/latency_stats.hpp"
#include "aftc/sim/simulation.hpp"
#include "case_recorder.hpp"

namespace aftc::supervisor {

struct HealthEntry {
  aftc_msgs::ComponentHealth msg;
  long long received_ns = 0;
};

/// What a SupervisorLink reads besides the health.
struct LinkOptions {
  bool record_truth = false;      ///< read the truth topic (run: recording)
  /// Keep the live system's fault commands (from short-lived `inject` processes) in this
  /// process's transient-local history, so that a restarted plant still receives them (launch).
  bool keep_fault_state = false;
};

/// The DDS side of the supervisor: writers for commands and a live table of component health.
class SupervisorLink {
 public:
  SupervisorLink(dds::Participant& p, unsigned vehicle_id, const LinkOptions& options = LinkOptions{});
  ~SupervisorLink();

  /// Components known (by name) with their last health; alive if heard within `alive_s`.
  std::map<std::string, HealthEntry> health() const;
  bool alive(const std::string& component, double alive_s = 1.0) const;
  /// Waits until every named component is alive, or the timeout. Returns the missing ones.
  std::vector<std::string> wait_alive(const std::vector<std::string>& names, double timeout_s) const;
  /// Waits until `pred(health of component)` holds, or the timeout.
  bool wait_health(const std::string& component, const std::function<bool(const aftc_msgs::ComponentHealth&)>& pred,
                   double timeout_s) const;

  void send(aftc_msgs::FaultCommand& c) { fault_writer_->write(c); }
  void send(aftc_msgs::ModeCommand& m) { mode_writer_->write(m); }
  void send(aftc_msgs::RunControl& r) { run_writer_->write(r); }
  /// Waits (at most timeout_s per topic) until every reader has acknowledged the fault, mode and
  /// run commands sent: before the process exits. False if one has not.
  bool delivered(double timeout_s) {
    const bool fault = fault_writer_->wait_acknowledged(timeout_s);  // each one waited for, even after a timeout
    const bool mode = mode_writer_->wait_acknowledged(timeout_s);
    const bool run = run_writer_->wait_acknowledged(timeout_s);
    return fault && mode && run;
  }
  int run_control_matched() const { return run_writer_->matched(); }
  int fault_matched() const { return fault_writer_->matched(); }

  // Recording (run): truth and commands of one run, by sample index.
  void start_recording(unsigned run_id);
  /// Distinct truth samples of the recorded run received so far.
  std::size_t recorded() const;
  /// Waits up to `wait_s` for new truth, then moves the contiguous run from `next` on into `out`
  /// and advances `next` past it; what was handed out is not kept here (nor taken again if it
  /// comes twice), so the link holds only samples that came ahead of a gap. A sample still
  /// missing when 2 s of later ones are here is lost for good (beyond the writer's history): it
  /// is skipped so that the recording goes on; the CSV shows the gap in its times, and the
  /// transport stats count it as missing. Returns false if the recording stalled for
  /// `stall_timeout_s` (or a stop was requested).
  bool poll_contiguous(unsigned long long& next, double wait_s, double stall_timeout_s,
                       std::vector<aftc_msgs::PlantTruth>& out);
  /// Ends the recording: later truth is ignored, what is held is dropped.
  void stop_recording();
  unsigned long long truth_deadline_missed() const;

  unsigned vehicle_id() const { return vehicle_id_; }

  /// LinkOptions::keep_fault_state: writes the live fault commands seen since the last call into this
  /// process's transient-local history (so that a restarted plant still gets them). Call from the
  /// supervisor's own thread.
  void republish_fault_state();

 private:
  unsigned vehicle_id_;
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::map<std::string, HealthEntry> health_;
  unsigned recording_run_ = 0;
  bool recording_ = false;
  std::map<unsigned long long, aftc_msgs::PlantTruth> truth_;  // received, not yet handed out
  unsigned long long handed_out_below_ = 0;  // samples below this seq were handed out (or skipped)
  std::size_t received_ = 0;                  // distinct samples of the run received
  long long last_progress_ns_ = 0;
  std::set<std::string> fault_ids_seen_;                  // live fault commands seen (kept)
  std::vector<aftc_msgs::FaultCommand> pending_republish_;  // to write into our own history

  std::unique_ptr<dds::Writer<aftc_msgs::FaultCommand, aftc_msgs::FaultCommandPubSubType>> fault_writer_;
  std::unique_ptr<dds::Writer<aftc_msgs::ModeCommand, aftc_msgs::ModeCommandPubSubType>> mode_writer_;
  std::unique_ptr<dds::Writer<aftc_msgs::RunControl, aftc_msgs::RunControlPubSubType>> run_writer_;
  std::unique_ptr<dds::Reader<aftc_msgs::ComponentHealth, aftc_msgs::ComponentHealthPubSubType>> health_reader_;
  std::unique_ptr<dds::Reader<aftc_msgs::PlantTruthBatch, aftc_msgs::PlantTruthBatchPubSubType>> truth_batch_reader_;
  std::unique_ptr<dds::Reader<aftc_msgs::FaultCommand, aftc_msgs::FaultCommandPubSubType>> fault_reader_;
};

/// The status table (one line per component, then the vehicle's fault/estimate/compensation).
std::string status_table(const SupervisorLink& link, double alive_s = 1.0);

/// The same as JSON: {"components": {name: {alive, host, pid, state, ...}}} for scripts and tests.
nlohmann::ordered_json status_json(const SupervisorLink& link, double alive_s = 1.0);

/// A mode command and whether the controller took it.
struct ModeOutcome {
  ControllerType controller = ControllerType::II;
  CompensationMode compensation = CompensationMode::Auto;
  bool taken = false;  ///< the controller's health showed the mode within the timeout
};

/// Sends the controller of `link` (which must be alive) a mode command: `controller` (passive, I,
/// II) and `compensation` (auto, on, off) by name, each empty to keep what the controller reports
/// now (names checked by the caller: an unknown one keeps it too), with id `id`; then waits up to
/// timeout_s for its health to show that mode. Shared by `mode` and the dashboard.
/// What a mode command asks of the wheelbase preview: the believed speed [m/s] (<= 0: unchanged)
/// and on/off (0 unchanged, 1 on, 2 off).
struct PreviewRequest {
  double speed_m_s = 0;
  int preview = 0;
};
ModeOutcome send_mode(SupervisorLink& link, unsigned vehicle_id, const std::string& controller,
                      const std::string& compensation, const std::string& id, double timeout_s,
                      const PreviewRequest& preview = {});

/// Before a supervisor command exits: waits until what it sent is delivered (SupervisorLink::delivered,
/// at most 5 s per topic), and says so on stderr if a reader did not acknowledge it.
void deliver_before_exit(SupervisorLink& link);

}  // namespace aftc::supervisor
