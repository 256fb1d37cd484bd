// aftc-observer: the augmented H-infinity fault observer (Theorem 1), discretized exactly, over DDS.
//
// Topics in : sensor (SensorSample y_k), command (ForceCommand u_k), run_control (RunControl)
// Topics out: estimate (FaultEstimate: f_hat_{k+1} [fault units] from y_k and u_k, residual of k,
//             detected flag), health (ComponentHealth, 10 Hz)
// Rates     : one estimate per sample. f_hat_{k+1} depends on data up to k only, so it is computed
//             while the plant integrates step k: the observer is off the critical path.
// Runs      : run control as for every node (../common/run_lifecycle.hpp); a run seen on the
//             samples without a prepare is joined at the next sample (state zero there).
#pragma once

#include <atomic>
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
#include "aftc/runtime/observer_core.hpp"

namespace aftc::observer {

struct ObserverNodeConfig {
  unsigned vehicle_id = 1;
  double rate_hz = 1000.0;
  DiagnosisConfig diagnosis;  ///< for the `detected` flag of the estimates
  ObserverSettings settings;  ///< lost-sample bridging (deploy/config/components.yaml)
};

/// Single-threaded: driven by a runner (runner.hpp), which calls poll() in its thread.
class ObserverNode final : public app::RunnerClient {
 public:
  /// `links`: the loop topics handed over by other nodes of this process (local_topic.hpp).
  ObserverNode(const ObserverNodeConfig& config, const LoopGains& design, dds::Participant& p,
               const app::LocalLinks& links = {});
  /// Its readers' conditions on the runner's WaitSet, and itself as a client.
  void attach(app::Runner& runner);
  /// Runs on a runner of its own until `stop` is set (the process passes app::stop_flag()).
  /// Returns the exit code.
  int run(const std::atomic<bool>& stop);
  app::PollResult poll(long long now_ns) noexcept override;
  void stopping() noexcept override;

 private:
  /// How the observer comes to a run: prepared by a run control (the run begins at sample 0),
  /// or joined on its samples (aligned to the next sample that arrives).
  enum class RunEntry { Prepared, Joined };
  void reset_for_run(unsigned run_id, RunEntry entry, dds::Timing timing = dds::Timing::Realtime);
  /// The lifecycle's decision on a run control, acted on. False if it was refused.
  bool on_run_control(const aftc_msgs::RunControl& c);
  /// Samples of a run other than the one held (or of one while none is held) arrived.
  bool other_run_seen() const;
  void on_sample(const aftc_msgs::SensorSample& s, long long received_ns);
  void on_command(const aftc_msgs::ForceCommand& c);
  /// Takes what the readers hold (controls, then commands and samples); true if anything.
  bool take_inputs();  ///< each message stamped when it is taken (never before it was there)
  bool drain();  // processes every sample whose command is there; true if any
  void publish_estimate(const aftc_msgs::SensorSample& sample, const ObserverOutput& out, bool detected);
  void publish_health();
  /// Samples that will never come (lost while frozen): bridged by prediction when at most
  /// settings.max_bridged_samples, else the estimate restarts at the first sample here.
  /// Returns false when nothing is lost (yet).
  bool resolve_lost_samples();
  static constexpr unsigned long long kUnaligned = ~0ULL;
  static constexpr long long kBridgedStamp = -1;  ///< marks a bridged (lost) sample

  ObserverNodeConfig config_;
  ObserverCore core_;
  FaultDiagnosis diagnosis_;
  app::PlantSilence plant_silence_;
  app::RejectLog reject_log_;
  dds::Writer<aftc_msgs::FaultEstimate, aftc_msgs::FaultEstimatePubSubType> estimate_writer_;
  dds::HealthPublisher health_;
  // Null where the topic comes from a node of this process (links_).
  std::unique_ptr<dds::Reader<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType>> sensor_reader_;
  std::unique_ptr<dds::Reader<aftc_msgs::ForceCommand, aftc_msgs::ForceCommandPubSubType>> command_reader_;
  std::unique_ptr<dds::Reader<aftc_msgs::RunControl, aftc_msgs::RunControlPubSubType>> run_reader_;
  app::LocalLinks links_;
  double sensor_deadline_ms_ = 0;  ///< of the sensor stream (its reader's, or the rate's when handed over)

  // Sample/command buffers draw their nodes from this pool: after the first periods every insert
  // reuses a freed node, so the loop does not allocate.
  std::pmr::unsynchronized_pool_resource pool_;
  std::pmr::map<unsigned long long, aftc_msgs::SensorSample> samples_{&pool_};   // by seq
  std::pmr::map<unsigned long long, aftc_msgs::ForceCommand> commands_{&pool_};  // by seq
  // Scratch of the polled readers (take)
  aftc_msgs::SensorSample sample_in_;
  aftc_msgs::ForceCommand command_in_;
  aftc_msgs::RunControl run_in_;
  app::RunLifecycle lifecycle_;
  unsigned latest_sample_run_ = 0;  ///< the run of the latest sample of another run (to join)
  bool sample_run_seen_ = false;
  long long last_sample_ns_ = 0;  ///< wall time of the last sample turned into an estimate (0: none)

  unsigned long long next_k_ = 0;
  std::array<double, 2> u_prev_{0, 0};
  std::array<double, 2> u_used_{0, 0};  ///< input of the last observer step
  bool have_u_used_ = false;
  unsigned long long corrections_ = 0;  ///< steps corrected to the input the plant really applied
  aftc_msgs::FaultEstimate estimate_;
  long long inputs_ns_ = 0;  ///< when the inputs of the estimate being computed were there
  unsigned long long processed_ = 0, held_commands_ = 0, rejected_inputs_ = 0, lost_samples_ = 0;
  app::RateMeter rate_;  ///< estimates per second (health loop_rate_hz)
  app::StreamDeadlines deadlines_;     ///< samples in, estimates out (real-time runs)
  unsigned long long run_samples_ = 0; ///< samples of the run prepared (0: until stopped)
  bool run_ended_ = false;             ///< its last sample was handled: no plant silence after it
};

}  // namespace aftc::observer
