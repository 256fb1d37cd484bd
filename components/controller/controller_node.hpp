// aftc-controller: Controller I (discretized weighted H-infinity K) plus fault compensation
// uC = -w M f_hat (Controller II) with the diagnosis, over DDS.
//
// Inputs are checked (aftc/input_checks.hpp): a sample that is not finite, physically impossible,
// duplicated or out of order is rejected, counted in the health and gets no command.
// Topics in : sensor (SensorSample, y per period), estimate (FaultEstimate, f_hat_k [fault
//             units]), mode_command (ModeCommand), run_control (RunControl)
// Topics out: command (ForceCommand, u = uN + uC [N], one per sample, seq = the sample's),
//             health (ComponentHealth, 10 Hz: sample -> command latency)
// Rates     : driven by the samples (the loop rate). lockstep: command k waits for estimate k;
//             realtime: the latest estimate is used if it is at most `settings.estimate_stale_samples` old,
//             else the observer counts as lost: compensation is withheld (Controller I only), the
//             commands and the health say so, and it resumes only after `settle_samples` fresh
//             estimates of a returning observer.
// Runs      : run control as for every node (../common/run_lifecycle.hpp); a run seen on the
//             samples without a prepare is joined (realtime) at its first sample here.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <memory_resource>
#include <mutex>
#include <optional>

#include "../common/construction_seam.hpp"
#include "../common/ordered_outbox.hpp"
#include "../common/plant_silence.hpp"
#include "../common/rate_meter.hpp"
#include "../common/reject_log.hpp"
#include "../common/run_lifecycle.hpp"
#include "../common/stream_deadlines.hpp"
#include "aftc/config/component_settings.hpp"
#include "aftc/dds/health.hpp"
#include "aftc/runtime/controller_core.hpp"
#include "aftc/runtime/latency_stats.hpp"
#include "estimate_gate.hpp"

namespace aftc::controller {

struct ControllerNodeConfig {
  unsigned vehicle_id = 1;
  double rate_hz = 1000.0;
  DiagnosisConfig diagnosis;
  IsolationConfig isolation;       ///< fault isolation and reconfiguration (the scenario's section isolation)
  ControllerType type = ControllerType::II;
  CompensationMode mode = CompensationMode::Auto;
  ControllerSettings settings;     ///< estimate staleness and settling (deploy/config/components.yaml)
  /// Writes from a thread of its own, never in a DDS callback (set by aftc-node for a process of
  /// several nodes: there the delivery thread runs the listeners; ordered_outbox.hpp).
  bool writes_on_own_thread = false;
  app::ConstructionSeam seam;  ///< tests only (construction_seam.hpp)
};

class ControllerNode {
 public:
  ControllerNode(const ControllerNodeConfig& config, const LoopGains& design, dds::Participant& p);
  ~ControllerNode();
  /// Runs until `stop` is set (the process passes app::stop_flag()). Returns the exit code.
  int run(const std::atomic<bool>& stop);

 private:
  /// An input as it reached the controller: when its listener had it (CLOCK_MONOTONIC ns).
  template <class T>
  struct Arrived {
    T msg;
    long long received_ns = 0;
  };
  // All of these need mutex_ held. The listeners call drain_locked() themselves.
  /// The node's state for a run the lifecycle now holds (prepared or joined).
  void reset_for_run(unsigned run_id);
  void drain_locked();
  void process_sample(const Arrived<aftc_msgs::SensorSample>& s);
  /// The estimate for sample k into `in`; returns the sample index of the estimate used.
  unsigned long long choose_estimate(unsigned long long k, ControllerInput& in);
  void reject(unsigned long long seq, const char* reason);
  void set_estimate_stamps(const Arrived<aftc_msgs::FaultEstimate>& e);
  /// Deadline monitoring for the run prepared: real time only, until its last sample.
  void arm_deadlines(dds::Timing timing, double duration_s);
  void on_mode_locked(const aftc_msgs::ModeCommand& mode);
  void on_run_control_locked(const aftc_msgs::RunControl& c);
  void publish_health_locked();
  /// Writes the commands made under the lock, in order; called without it (ordered_outbox.hpp).
  void flush_commands() noexcept;

  ControllerNodeConfig config_;
  ControllerCore core_;
  app::PlantSilence plant_silence_;
  app::RejectLog reject_log_;
  dds::Writer<aftc_msgs::ForceCommand, aftc_msgs::ForceCommandPubSubType> command_writer_;
  dds::HealthPublisher health_;
  std::unique_ptr<dds::Reader<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType>> sensor_reader_;
  std::unique_ptr<dds::Reader<aftc_msgs::FaultEstimate, aftc_msgs::FaultEstimatePubSubType>> estimate_reader_;
  std::unique_ptr<dds::Reader<aftc_msgs::ModeCommand, aftc_msgs::ModeCommandPubSubType>> mode_reader_;
  std::unique_ptr<dds::Reader<aftc_msgs::RunControl, aftc_msgs::RunControlPubSubType>> run_reader_;

  const std::atomic<bool>* stop_ = nullptr;  ///< set by run()
  // A reader can call its listener before the constructor has created the next one (a live
  // plant streams at once): the listeners drop samples until the node is complete.
  std::atomic<bool> constructed_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  // Sample/command buffers draw their nodes from this pool (guarded by mutex_, like them): after
  // the first periods every insert reuses a freed node, so the listeners do not allocate.
  std::pmr::unsynchronized_pool_resource pool_;
  std::pmr::deque<Arrived<aftc_msgs::SensorSample>> samples_{&pool_};
  std::pmr::map<unsigned long long, Arrived<aftc_msgs::FaultEstimate>> estimates_{&pool_};  // current run, by seq
  /// Commands made, not yet written (ordered_outbox.hpp)
  app::OrderedOutbox<aftc_msgs::ForceCommand> commands_out_{[this](aftc_msgs::ForceCommand& m) { command_writer_.write(m); }};
  std::optional<Arrived<aftc_msgs::FaultEstimate>> latest_estimate_;
  std::optional<aftc_msgs::ModeCommand> mode_inbox_;
  std::optional<aftc_msgs::RunControl> run_inbox_;

  app::RunLifecycle lifecycle_;
  long long last_sample_ns_ = 0;   ///< wall time of the last sample answered (0: none)
  bool compensation_logged_ = false;  ///< compensation as last logged (a switch is logged)
  bool processed_in_run_ = false;  ///< a sample of the current run was answered (last_seq_ valid)
  EstimateGate gate_;  ///< realtime: observer lost / settled (estimate_gate.hpp)
  unsigned long long last_seq_ = 0;
  aftc_msgs::ForceCommand command_;
  ControllerOutput last_output_;
  LatencyStats latency_us_;
  app::StreamDeadlines deadlines_;    ///< samples in, commands out (real-time runs)
  unsigned long long run_samples_ = 0; ///< samples of the run prepared (0: until stopped)
  unsigned long long rejected_inputs_ = 0, stale_estimates_ = 0, processed_ = 0;
  app::RateMeter rate_;  ///< commands per second (health loop_rate_hz)
};

}  // namespace aftc::controller
