// aftc-plant: the half-car plant core (CVODE) with its road and actuator faults, over DDS.
//
// Topics in : command (ForceCommand, u [N], per sample), fault_command (FaultCommand, reliable
//             transient-local), run_control (RunControl)
// Topics out: sensor (SensorSample, y = [zs' m/s, phi' rad/s, defl_f m, defl_r m], one per loop
//             period), truth_batch (PlantTruthBatch: the truth of every step, 32 steps a message,
//             written at the latest 10 ms (real time) or 20 ms (lockstep) after its first step),
//             health (ComponentHealth, 10 Hz)
// Rates     : the loop rate (default 1 kHz). realtime: paced by CLOCK_MONOTONIC with absolute
//             deadlines; a command that has not arrived within the budget (0.8 T from the sample's
//             publication) is counted late and the previous one is held; after 5 periods without
//             any, the actuators go to the safe state (zero force, the passive suspension) until
//             commands return. A plant that falls behind catches up (up to 20 periods) or
//             re-anchors its schedule (realtime_schedule.hpp), without blaming the controller.
//             lockstep: step k waits for command k (deterministic). One controller per vehicle:
//             commands from a second writer are refused while the first is alive.
// Threading : single-threaded, driven by a runner (../common/runner.hpp): poll() takes the
//             inputs, steps, publishes; in real time it asks to be polled again at the next
//             sample's due time or at the end of the command's budget.
// Runs      : run control as for every node (../common/run_lifecycle.hpp); a Stop ends the run,
//             a Start of a run this process did not prepare is refused (another plant process
//             began it: a restarted plant waits at rest for a new run),
//             --autostart starts a live run (road repeating unless a duration is given) once its
//             command comes from a controller and two readers take its samples (observer and
//             controller, in this process or over DDS) for kAutostartSettleNs, or after
//             autostart_wait_s without them; faults sent for the run in progress meanwhile are its.
//             An integration that fails ends the run: actuators at zero force, health `failed`
//             with the solver's code, the time and the reason, until the next run is prepared.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <memory_resource>
#include <optional>
#include <set>

#include "../common/local_topic.hpp"
#include "../common/rate_meter.hpp"
#include "../common/run_lifecycle.hpp"
#include "../common/runner.hpp"
#include "../common/stream_deadlines.hpp"
#include "aftc/config/component_settings.hpp"
#include "aftc/dds/endpoint.hpp"
#include "aftc/dds/health.hpp"
#include "aftc/dds/run_control.hpp"
#include "aftc/dds/topics.hpp"
#include "aftc/runtime/latency_stats.hpp"
#include "aftc/runtime/plant_core.hpp"
#include "aftc/sim/scenario.hpp"
#include "realtime_schedule.hpp"
#include "safe_state.hpp"

namespace aftc::plant {

struct PlantNodeConfig {
  Scenario scenario;               ///< road, plant options, duration (the vehicle comes from it too)
  unsigned vehicle_id = 1;
  double rate_hz = 1000.0;
  dds::Timing autostart_timing = dds::Timing::Realtime;
  bool autostart = false;          ///< start a live run at once (no supervisor needed), road repeating
  double autostart_duration_s = 0; ///< <= 0: until stopped
  /// The autostart waits at most this long for its controller and observer [s] (0: starts at once).
  double autostart_wait_s = 3.0;
  PlantSettings settings;          ///< budget, safe state, lag (deploy/config/components.yaml)
};

class PlantNode final : public app::RunnerClient {
 public:
  /// `links`: the loop topics handed over by other nodes of this process (local_topic.hpp).
  PlantNode(const PlantNodeConfig& config, dds::Participant& participant, const app::LocalLinks& links = {});
  /// Its readers' conditions on the runner's WaitSet, and itself as a client.
  void attach(app::Runner& runner);
  /// Runs on a runner of its own until `stop` is set (the process passes app::stop_flag()).
  /// Returns the exit code.
  int run(const std::atomic<bool>& stop);
  app::PollResult poll(long long now_ns) noexcept override;
  void stopping() noexcept override;

 private:
  /// The run held (its id, timing and whether it steps are the lifecycle's).
  struct Run {
    double duration_s = 0;
    std::string case_name;
    std::unique_ptr<RoadProfile> road;
    std::unique_ptr<PlantCore> core;
    unsigned long long k = 0;
  };
  /// A command as it reached the plant: when it was taken (CLOCK_MONOTONIC ns).
  struct ArrivedCommand {
    aftc_msgs::ForceCommand command;
    long long received_ns = 0;
  };
  /// The stage stamps of the step being made (truth k carries them; docs/timing.md).
  struct StepStamps {
    long long received_ns = 0;        ///< command k reached the plant (0: not within its budget)
    long long deadline_ns = 0;        ///< realtime: the budget's end for command k (0: lockstep)
    long long late_prev_received_ns = 0; ///< command k-1 came after its budget, at this time (0: on time or never)
    long long start_ns = 0, end_ns = 0;  ///< the integration of step k
  };
  /// The force applied over one step, and why.
  struct AppliedCommand {
    std::array<double, 2> u{};
    bool late = false;     ///< the command missed its budget or was rejected: the held one applies
    bool missing = false;  ///< safe state: zero force
  };

  /// A command of this vehicle (its writer checked) reached the plant at `received_ns`.
  void on_command(const aftc_msgs::ForceCommand& c, long long received_ns);
  /// Takes what the readers hold: faults, then the latest run control, then commands (each stamped
  /// when it is taken, never before it was there). True if anything.
  bool take_inputs();
  /// Lockstep: steps while command k of the run is here and the recorder keeps up. True if it stepped.
  bool step_lockstep();
  /// Lockstep: false while the recorder has not acknowledged the truth sent (checked every kTruthCheck).
  bool truth_backlog_ok();
  static constexpr unsigned long kTruthCheck = 1024;
  /// Writes the truths batched so far (none: nothing).
  void flush_truth();
  /// A batch waits at most this long for more steps [ns]: lockstep (a slow or stalled loop), real
  /// time (10 steps at 1 kHz: the recorder and the dashboard get the truth 10 ms late at most).
  static constexpr long long kTruthBatchWaitNs = 20000000;
  /// --autostart: once the controller and observer are there, it waits this long for the links
  /// between them [ns] (at most PlantNodeConfig::autostart_wait_s in all).
  static constexpr long long kAutostartSettleNs = 300000000LL;
  static constexpr long long kRealtimeTruthWaitNs = 10000000;
  /// Real time: the step whose budget ended or whose command came, and the sample due; sets
  /// `next_ns` to when it must look again. True if it did anything.
  bool step_realtime(long long now_ns, long long& next_ns);
  /// A command of the run reached the plant at `received_ns`: the deadline monitor, the round
  /// trip (sample published -> command here), a late arrival.
  void note_arrival(const aftc_msgs::ForceCommand& c, long long received_ns);
  /// The run stopped stepping: deadline monitoring ends with it.
  void end_monitoring();
  bool accept_writer(const eprosima::fastrtps::rtps::InstanceHandle_t& writer, long long now_ns);
  void on_run_control(const aftc_msgs::RunControl& c);
  void prepare(unsigned run_id, dds::Timing timing, double duration_s, const std::string& name);
  /// prepare(), or on failure a refusal in the health (the plant stays as it was).
  bool try_prepare(unsigned run_id, dds::Timing timing, double duration_s, const std::string& name);
  /// Begins stepping the run held at `now_ns` and publishes its first sample.
  void start_run(long long now_ns);
  void autostart();
  bool realtime_running() const;
  /// One plant step with command k (nullptr: none came, the held one applies); publishes
  /// truth k unless `truth_now` is false (then the caller publishes pending_truth_ after the next
  /// sample: lockstep, the sample first on the critical path). False: the integration failed.
  bool advance(const aftc_msgs::ForceCommand* cmd, bool truth_now = true);
  AppliedCommand applied_command(const aftc_msgs::ForceCommand* cmd);
  /// Truth k: step k made with `a` (command `cmd`), sample k as published.
  void publish_truth(unsigned long long k, const AppliedCommand& a, const aftc_msgs::ForceCommand* cmd,
                     const aftc_msgs::SensorSample& sample_k);
  /// Realtime: the command for step k if it came (nullptr: late, the held one applies); sets stamps_.
  const aftc_msgs::ForceCommand* take_command(unsigned long long k);
  /// Publishes sample run_.k; in real time the budget of command k runs from now.
  void publish_sample();
  void publish_health();
  /// The run held failed (its integration): the health says failed until the next prepare.
  bool failed() const { return failure_.run_id != 0 && failure_.run_id == lifecycle_.run_id() && !lifecycle_.running(); }
  std::string health_detail(long long now_ns, unsigned long long foreign_commands, long long foreign_command_ns) const;
  void apply_fault(const aftc_msgs::FaultCommand& c);
  dds::Refusal schedule_fault(const aftc_msgs::FaultCommand& c, FaultEvent& e);

  PlantNodeConfig config_;
  HalfCarModel model_;
  double period_s_;
  RealtimeSchedule schedule_;  ///< realtime: when samples are due
  dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> sensor_writer_;
  dds::Writer<aftc_msgs::PlantTruthBatch, aftc_msgs::PlantTruthBatchPubSubType> truth_batch_writer_;
  aftc_msgs::PlantTruthBatch batch_;  ///< the truths not written yet (one run)
  long long batch_first_ns_ = 0;      ///< when its first truth was made
  dds::HealthPublisher health_;
  /// Null where the commands come from a controller of this process (links_).
  std::unique_ptr<dds::Reader<aftc_msgs::ForceCommand, aftc_msgs::ForceCommandPubSubType>> command_reader_;
  std::unique_ptr<dds::Reader<aftc_msgs::FaultCommand, aftc_msgs::FaultCommandPubSubType>> fault_reader_;
  std::unique_ptr<dds::Reader<aftc_msgs::RunControl, aftc_msgs::RunControlPubSubType>> run_reader_;
  app::LocalLinks links_;
  double command_deadline_ms_ = 0;  ///< of the command stream (its reader's, or the rate's when handed over)
  bool autostart_pending_ = false;  ///< --autostart: the live run starts when the loop is there
  long long autostart_since_ns_ = 0;  ///< the first poll with the autostart pending (0: none yet)
  long long loop_present_since_ns_ = 0;  ///< since when loop_present() (0: not yet)
  /// The loop's other nodes are there: a controller's commands and two sample readers.
  bool loop_present() const noexcept;
  /// --autostart: starts the live run once the loop is there or the wait is over; true if it did.
  bool autostart_when_ready(long long now_ns) noexcept;

  // Command buffers draw their nodes from this pool: after the first periods every insert reuses
  // a freed node, so the loop does not allocate.
  std::pmr::unsynchronized_pool_resource pool_;
  std::pmr::map<unsigned long long, ArrivedCommand> commands_{&pool_};  // by seq, run commands_run_ only
  unsigned commands_run_ = 0;
  app::StreamDeadlines deadlines_;  ///< commands in, samples out
  LatencyStats round_trip_us_;      ///< sample published -> command reached the plant, every command of the run
  unsigned long long late_seq_ = ~0ULL;  ///< the last command that missed its budget
  long long late_received_ns_ = 0;       ///< when it came after all (0: not yet)
  StepStamps stamps_;
  struct PendingTruth {
    unsigned long long k = 0;
    AppliedCommand applied;
  };
  PendingTruth pending_truth_;           ///< the step just made
  unsigned long truths_unchecked_ = 0;   ///< truths written since the recorder last had them all
  unsigned long long truth_waits_ = 0;   ///< lockstep steps deferred for the recorder
  bool truth_deferred_ = false;          ///< the last lockstep poll deferred a step (poll again soon)
  /// Real time: waiting for command run_.k until budget_ns_, or for the due time tick_ns_ of sample run_.k.
  enum class Phase { AwaitCommand, AwaitTick };
  Phase phase_ = Phase::AwaitCommand;
  long long budget_ns_ = 0, tick_ns_ = 0;
  /// Commands of the run that reached the plant since the last truth: truth k carries them.
  struct Arrivals {
    unsigned long count = 0;
    long long first_ns = 0, last_ns = 0;
  };
  Arrivals arrivals_;
  // Scratch of the polled readers (take)
  aftc_msgs::ForceCommand command_in_;
  aftc_msgs::ForceCommand taken_;  ///< real time: the command of the step being made
  aftc_msgs::FaultCommand fault_in_;
  aftc_msgs::RunControl run_in_;

  app::RunLifecycle lifecycle_;
  Run run_;
  /// The last run whose integration failed (run_id 0: none): the solver's code, the simulated
  /// time of the step that failed and the reason. The health shows state failed until the next
  /// run is prepared; failed_run_id stays until another run fails.
  struct Failure {
    unsigned run_id = 0;
    int code = 0;
    double t_s = 0;
    std::string reason;
  };
  Failure failure_;
  std::map<unsigned, std::vector<FaultEvent>> pending_faults_;  // by run id (0: the live system)
  std::set<std::string> applied_fault_ids_;  // "<run>/<id>"
  std::array<double, 2> u_held_{0, 0};
  aftc_msgs::SensorSample sample_;
  aftc_msgs::PlantTruth truth_;
  unsigned long long late_commands_ = 0, rejected_inputs_ = 0;
  unsigned long long clamped_commands_ = 0;  ///< commands beyond the command limit (clamped)
  SafeStateRule safe_state_;  ///< actuators at zero force while the controller is silent (safe_state.hpp)
  eprosima::fastrtps::rtps::InstanceHandle_t controller_writer_;
  bool controller_writer_set_ = false;
  long long controller_writer_seen_ns_ = 0;
  unsigned long long foreign_commands_ = 0;  ///< commands refused from a second controller
  long long foreign_command_ns_ = 0;
  unsigned long fault_commands_received_ = 0;
  app::RateMeter rate_;  ///< steps per second (health loop_rate_hz)
  double measured_rate_hz_ = 0;
};

}  // namespace aftc::plant
