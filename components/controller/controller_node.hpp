// aftc-controller: Controller I (discretized weighted H-infinity K) plus fault compensation
// uC = -w M f_hat (Controller II) with the diagnosis, over DDS.
//
// Inputs are checked (aftc/input_checks.hpp): a sample that is not finite, physically impossible,
// duplicated or out of order is rejected, counted in the health and gets no command.
// Topics in : sensor (SensorSample, y per period), estimate (FaultEstimate, f_hat_k [fault
//             units]), mode_command (ModeCommand: controller, compensation, and the speed [m/s]
//             the wheelbase preview believes), run_control (RunControl)
// Topics out: command (ForceCommand, u = uN + uC [N], one per sample, seq = the sample's),
//             health (ComponentHealth, 10 Hz: sample -> command latency)
// Rates     : driven by the samples (the loop rate). lockstep: command k waits for estimate k;
//             realtime: the latest estimate is used if it is at most `settings.estimate_stale_samples` old,
//             else the observer counts as lost: compensation is withheld (Controller I only), the
//             commands and the health say so. It resumes at once when the estimates come back
//             unbroken (one writer, every sample: the observer was late), else after
//             `settle_samples` fresh estimates of a restarted observer.
// Runs      : run control as for every node (../common/run_lifecycle.hpp); a run seen on the
//             samples without a prepare is joined (realtime) at its first sample here.
#pragma once

#include <array>
#include <atomic>
#include <deque>
#include <map>
#include <memory>
#include <memory_resource>
#include <optional>

#include "../common/local_topic.hpp"
#include "../common/plant_silence.hpp"
#include "../common/rate_meter.hpp"
#include "../common/reject_log.hpp"
#include "../common/run_lifecycle.hpp"
#include "../common/runner.hpp"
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
  /// The wheelbase preview at run time (the scenario's section preview, its speed the road's);
  /// live: ModeCommand speed_m_s and preview.
  PreviewConfig preview;
};

/// Single-threaded: driven by a runner (runner.hpp), which calls poll() in its thread.
class ControllerNode final : public app::RunnerClient {
 public:
  /// `links`: the loop topics handed over by other nodes of this process (local_topic.hpp).
  ControllerNode(const ControllerNodeConfig& config, const LoopGains& design, dds::Participant& p,
                 const app::LocalLinks& links = {});
  /// Its readers' conditions on the runner's WaitSet, and itself as a client.
  void attach(app::Runner& runner);
  /// Runs on a runner of its own until `stop` is set (the process passes app::stop_flag()).
  /// Returns the exit code.
  int run(const std::atomic<bool>& stop);
  app::PollResult poll(long long now_ns) noexcept override;
  void stopping() noexcept override;

 private:
  /// An input as it reached the controller: when its listener had it (CLOCK_MONOTONIC ns).
  template <class T>
  struct Arrived {
    T msg;
    long long received_ns = 0;
  };
  /// The node's state for a run the lifecycle now holds (prepared or joined).
  void reset_for_run(unsigned run_id);
  void on_sample(const aftc_msgs::SensorSample& s, long long received_ns);
  /// The writer an estimate came from (its publication handle; all zeros: this process's observer).
  using WriterId = std::array<unsigned char, 16>;
  void on_estimate(const aftc_msgs::FaultEstimate& e, long long received_ns, const WriterId& writer);
  /// Takes what the readers hold (in order: controls, estimates, samples); true if anything.
  bool take_inputs();  ///< each message stamped when it is taken (never before it was there)
  /// Answers every sample whose inputs are complete; true if any.
  bool drain();
  void process_sample(const Arrived<aftc_msgs::SensorSample>& s);
  /// The estimate for sample k into `in`; returns the sample index of the estimate used.
  unsigned long long choose_estimate(unsigned long long k, ControllerInput& in);
  void reject(unsigned long long seq, const char* reason);
  void set_estimate_stamps(const Arrived<aftc_msgs::FaultEstimate>& e);
  /// Deadline monitoring for the run prepared: real time only, until its last sample.
  void arm_deadlines(dds::Timing timing, double duration_s);
  void on_mode(const aftc_msgs::ModeCommand& mode);
  /// The believed speed and preview on/off of a mode command (0: unchanged).
  void apply_preview_mode(const aftc_msgs::ModeCommand& mode);
  void on_run_control(const aftc_msgs::RunControl& c);
  void publish_health();

  ControllerNodeConfig config_;
  ControllerCore core_;
  app::PlantSilence plant_silence_;
  app::RejectLog reject_log_;
  dds::Writer<aftc_msgs::ForceCommand, aftc_msgs::ForceCommandPubSubType> command_writer_;
  dds::HealthPublisher health_;
  // Null where the topic comes from a node of this process (links_).
  std::unique_ptr<dds::Reader<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType>> sensor_reader_;
  std::unique_ptr<dds::Reader<aftc_msgs::FaultEstimate, aftc_msgs::FaultEstimatePubSubType>> estimate_reader_;
  std::unique_ptr<dds::Reader<aftc_msgs::ModeCommand, aftc_msgs::ModeCommandPubSubType>> mode_reader_;
  std::unique_ptr<dds::Reader<aftc_msgs::RunControl, aftc_msgs::RunControlPubSubType>> run_reader_;
  app::LocalLinks links_;
  double sensor_deadline_ms_ = 0;  ///< of the sensor stream (its reader's, or the rate's when handed over)

  // Sample/estimate buffers draw their nodes from this pool: after the first periods every insert
  // reuses a freed node, so the loop does not allocate.
  std::pmr::unsynchronized_pool_resource pool_;
  std::pmr::deque<Arrived<aftc_msgs::SensorSample>> samples_{&pool_};
  std::pmr::map<unsigned long long, Arrived<aftc_msgs::FaultEstimate>> estimates_{&pool_};  // current run, by seq
  std::optional<Arrived<aftc_msgs::FaultEstimate>> latest_estimate_;
  // The stretch of consecutive estimates (one writer, no sample missing) the newest ends: the
  // gate resumes compensation at once when it spans a loss (the observer was late, not reset).
  WriterId estimate_writer_{};
  unsigned long long unbroken_since_ = 0;
  // Scratch of the polled readers (take)
  aftc_msgs::SensorSample sample_in_;
  aftc_msgs::FaultEstimate estimate_in_;
  aftc_msgs::ModeCommand mode_in_;
  aftc_msgs::RunControl run_in_;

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
  bool run_ended_ = false;             ///< its last sample was handled: no plant silence after it
  unsigned long long rejected_inputs_ = 0, stale_estimates_ = 0, processed_ = 0;
  app::RateMeter rate_;  ///< commands per second (health loop_rate_hz)
};

}  // namespace aftc::controller
