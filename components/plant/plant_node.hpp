// aftc-plant: the half-car plant core (CVODE) with its road and actuator faults, over DDS.
//
// Topics in : command (ForceCommand, u [N], per sample), fault_command (FaultCommand, reliable
//             transient-local), run_control (RunControl)
// Topics out: sensor (SensorSample, y = [zs' m/s, phi' rad/s, defl_f m, defl_r m], one per loop
//             period), truth (PlantTruth, one per period), health (ComponentHealth, 10 Hz)
// Rates     : the loop rate (default 1 kHz). realtime: paced by CLOCK_MONOTONIC with absolute
//             deadlines; a command that has not arrived within the budget (0.8 T from the sample's
//             publication) is counted late and the previous one is held; after 5 periods without
//             any, the actuators go to the safe state (zero force, the passive suspension) until
//             commands return. A plant that falls behind catches up (up to 20 periods) or
//             re-anchors its schedule (realtime_schedule.hpp), without blaming the controller.
//             lockstep: step k waits for command k (deterministic). One controller per vehicle:
//             commands from a second writer are refused while the first is alive.
// Runs      : run control as for every node (../common/run_lifecycle.hpp); a Stop ends the run,
//             --autostart starts a live run at once (road repeating unless a duration is given).
//             An integration that fails ends the run: actuators at zero force, health `failed`
//             with the solver's code, the time and the reason, until the next run is prepared.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <memory_resource>
#include <mutex>
#include <optional>
#include <set>

#include "../common/ordered_outbox.hpp"
#include "../common/rate_meter.hpp"
#include "../common/run_lifecycle.hpp"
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
  PlantSettings settings;          ///< budget, safe state, lag (deploy/config/components.yaml)
  /// Writes samples and truth from threads of their own, never in a DDS callback (set by
  /// aftc-node for a process of several nodes: there the delivery thread runs the listeners).
  bool writes_on_own_thread = false;
};

class PlantNode {
 public:
  PlantNode(const PlantNodeConfig& config, dds::Participant& participant);
  ~PlantNode();
  /// Runs until `stop` is set (the process passes app::stop_flag()). Returns the exit code.
  int run(const std::atomic<bool>& stop);

 private:
  /// The run held (its id, timing and whether it steps are the lifecycle's).
  struct Run {
    double duration_s = 0;
    std::string case_name;
    std::unique_ptr<RoadProfile> road;
    std::unique_ptr<PlantCore> core;
    unsigned long long k = 0;
  };
  /// A command as it reached the plant: when its listener had it (CLOCK_MONOTONIC ns).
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

  void on_command(const aftc_msgs::ForceCommand& c);
  /// Lockstep: command k steps the plant at once, in the listener. False: not a lockstep step.
  bool step_lockstep(const aftc_msgs::ForceCommand& c, long long received_ns);
  /// A command of the run reached the plant at `received_ns`: the deadline monitor, the round
  /// trip (sample published -> command here), a late arrival. Needs mutex_.
  void note_arrival_locked(const aftc_msgs::ForceCommand& c, long long received_ns);
  /// The run stopped stepping: deadline monitoring ends with it. Needs step_mutex_.
  void end_monitoring();
  bool accept_writer(const eprosima::fastrtps::rtps::InstanceHandle_t& writer);
  void on_fault_command(const aftc_msgs::FaultCommand& c);
  void handle_controls();
  void on_run_control(const aftc_msgs::RunControl& c);  // needs step_mutex_
  void prepare(unsigned run_id, dds::Timing timing, double duration_s, const std::string& name);
  /// prepare(), or on failure a refusal in the health (the plant stays as it was). Needs step_mutex_.
  bool try_prepare(unsigned run_id, dds::Timing timing, double duration_s, const std::string& name);
  /// Begins stepping the run held at `now_ns` and publishes its first sample. Needs step_mutex_.
  void start_run(long long now_ns);
  void autostart();
  bool realtime_running();
  void step_once_realtime();
  /// One plant step with command k (nullptr: none came, the held one applies); publishes
  /// truth k unless `truth_now` is false (then the caller publishes pending_truth_ after the next
  /// sample: lockstep, the sample first on the critical path). False: the integration failed.
  /// Needs step_mutex_.
  bool advance_locked(const aftc_msgs::ForceCommand* cmd, bool truth_now = true);
  AppliedCommand applied_command(const aftc_msgs::ForceCommand* cmd);
  /// Truth k: step k made with `a` (command `cmd`), sample k as published.
  void publish_truth(unsigned long long k, const AppliedCommand& a, const aftc_msgs::ForceCommand* cmd,
                     const aftc_msgs::SensorSample& sample_k);
  bool wait_command(unsigned long long k, long long deadline_ns, ArrivedCommand& out);
  /// Realtime: the command for step k as waited for (nullptr: late, the held one applies); sets stamps_.
  const aftc_msgs::ForceCommand* take_command(unsigned long long k, bool got, const ArrivedCommand& arrived);
  void wait_for_controls();
  void publish_sample();
  void publish_health();
  /// Samples and truth go to the writer threads (needs step_mutex_): composed, and not real time.
  bool queue_writes() const;
  /// Writes a sample or the truth where queue_writes() says: queued to `out`'s writer thread, or now.
  template <class Msg>
  void send(app::OrderedOutbox<Msg>& out, Msg& m);
  /// The run held failed (its integration): the health says failed until the next prepare.
  bool failed() const { return failure_.run_id != 0 && failure_.run_id == lifecycle_.run_id() && !lifecycle_.running(); }
  std::string health_detail(long long now_ns, unsigned long long foreign_commands, long long foreign_command_ns) const;
  void apply_fault(const aftc_msgs::FaultCommand& c);
  dds::Refusal schedule_fault(const aftc_msgs::FaultCommand& c, FaultEvent& e);

  PlantNodeConfig config_;
  HalfCarModel model_;
  double period_s_;
  RealtimeSchedule schedule_;  ///< realtime: when samples are due; guarded by step_mutex_
  dds::Writer<aftc_msgs::SensorSample, aftc_msgs::SensorSamplePubSubType> sensor_writer_;
  dds::Writer<aftc_msgs::PlantTruth, aftc_msgs::PlantTruthPubSubType> truth_writer_;
  // Samples and truth: queued to writer threads of their own or written now (send, queue_writes).
  app::OrderedOutbox<aftc_msgs::SensorSample> samples_out_{[this](aftc_msgs::SensorSample& m) { sensor_writer_.write(m); }};
  app::OrderedOutbox<aftc_msgs::PlantTruth> truth_out_{[this](aftc_msgs::PlantTruth& m) { truth_writer_.write(m); }};
  dds::HealthPublisher health_;  ///< its message is guarded by step_mutex_
  std::unique_ptr<dds::Reader<aftc_msgs::ForceCommand, aftc_msgs::ForceCommandPubSubType>> command_reader_;
  std::unique_ptr<dds::Reader<aftc_msgs::FaultCommand, aftc_msgs::FaultCommandPubSubType>> fault_reader_;
  std::unique_ptr<dds::Reader<aftc_msgs::RunControl, aftc_msgs::RunControlPubSubType>> run_reader_;

  std::mutex step_mutex_;  ///< guards the lifecycle, run_ and the plant core (loop thread and command listener)
  const std::atomic<bool>* stop_ = nullptr;  ///< set by run()
  std::mutex mutex_;       ///< guards the inboxes below
  std::condition_variable cv_;
  // Sample/command buffers draw their nodes from this pool (guarded by mutex_, like them): after
  // the first periods every insert reuses a freed node, so the listeners do not allocate.
  std::pmr::unsynchronized_pool_resource pool_;
  std::pmr::map<unsigned long long, ArrivedCommand> commands_{&pool_};  // by seq, run commands_run_ only
  unsigned commands_run_ = 0;
  app::StreamDeadlines deadlines_;  ///< commands in, samples out (guarded by mutex_)
  LatencyStats round_trip_us_;      ///< sample published -> command reached the plant, every command of the run (mutex_)
  unsigned long long late_seq_ = ~0ULL;  ///< the last command that missed its budget (mutex_)
  long long late_received_ns_ = 0;       ///< when it came after all (0: not yet)
  StepStamps stamps_;                    ///< guarded by step_mutex_
  struct PendingTruth {
    unsigned long long k = 0;
    AppliedCommand applied;
  };
  PendingTruth pending_truth_;           ///< the step just made (step_mutex_)
  std::atomic<bool> lockstep_{false};    ///< a lockstep run is stepping: the command listener steps it
  /// Commands of the run that reached the plant since the last truth (mutex_): truth k carries them.
  struct Arrivals {
    unsigned long count = 0;
    long long first_ns = 0, last_ns = 0;
  };
  Arrivals arrivals_;
  std::deque<aftc_msgs::FaultCommand> fault_inbox_;
  std::optional<aftc_msgs::RunControl> run_inbox_;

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
  std::mutex writer_mutex_;  ///< guards the controller-writer lock below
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
