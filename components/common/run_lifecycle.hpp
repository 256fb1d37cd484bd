// The run lifecycle the three nodes share (pure: no DDS, no clock; times are given):
//
//   - a Prepare or Start the node cannot do (dds::run_control_refusal: unknown action or timing,
//     duration, another loop rate) is refused: the node carries on as it was, and its health
//     names the refused run and the reason until the next accepted Prepare/Start;
//   - a Prepare or Start for a run other than the one held prepares that run; one for the run
//     held changes nothing, except that a Start starts it if it is not stepping (the plant);
//   - a Stop ends the plant's run; observer and controller keep theirs (they act only on
//     samples, and say so when the plant falls silent: plant_silence.hpp);
//   - a node driven by samples (observer, controller) joins a run it sees on the samples without
//     being prepared for it (a live plant, or a node restarted mid-run), except samples of
//     another run within a grace time after a prepare (stragglers of the run it left);
//   - a run started without a supervisor (the plant's --autostart) gets a live run id.
//
// The lifecycle decides; the node acts and then reports what it did (prepared, joined, started,
// finished, stopped, refused), so that a prepare that fails leaves the current run alone.
#pragma once

#include <string>

#include "aftc/dds/run_control.hpp"

namespace aftc::app {

/// The fields of a RunControl the lifecycle needs (wire values).
struct RunRequest {
  unsigned run_id = 0;
  unsigned char action = 0;  ///< dds::RunAction
  unsigned char timing = 0;  ///< dds::Timing
  double duration_s = 0;
  double rate_hz = 0;
};

/// What a node does with a run control.
struct RunDecision {
  bool refused = false;  ///< a Prepare/Start this node cannot do (`reason`): nothing changes
  bool stop = false;     ///< a Stop: the plant ends its run, observer and controller keep theirs
  bool prepare = false;  ///< prepare (reset for) the requested run
  bool start = false;    ///< a Start of a run that is not stepping: the plant begins stepping
  std::string reason;    ///< why it was refused
};

/// The run of a sample, as a node driven by samples sees it.
enum class SampleRun {
  Current,    ///< the run held
  Straggler,  ///< another run, within the grace time after a prepare: drop the sample
  Other,      ///< another run: join it
};

class RunLifecycle {
 public:
  struct Options {
    double loop_rate_hz = 1000.0;  ///< the node's rate: a run at another rate is refused
    double straggler_grace_s = 1.0;
  };

  explicit RunLifecycle(const Options& options);

  /// The rule above for one run control. Accepted Prepare/Start clear the last refusal, a
  /// refused one records it; nothing else changes until the node reports what it did.
  RunDecision on_control(const RunRequest& request);
  /// The run of a sample received at `now_ns`.
  SampleRun sample_run(unsigned run_id, long long now_ns) const;

  /// The node prepared `run_id` at `now_ns` (a run control): samples of other runs are
  /// stragglers for the grace time.
  void prepared(unsigned run_id, dds::Timing timing, long long now_ns);
  /// The node joined `run_id`, seen on its samples (realtime).
  void joined(unsigned run_id);
  /// The plant began stepping the run held.
  void started();
  /// The plant's run ended by itself (its duration, or a failed step): it stays held, a Start
  /// resumes it.
  void finished();
  /// The run ended (a Stop): none is held.
  void stopped();
  /// A run control for `run_id` was refused after the decision (e.g. its prepare failed).
  void refuse(unsigned run_id, const std::string& reason);

  bool holds_run() const noexcept { return holds_; }
  /// The run held, or the last one held (0: none yet).
  unsigned run_id() const noexcept { return run_id_; }
  dds::Timing timing() const noexcept { return timing_; }
  /// The plant is stepping the run held.
  bool running() const noexcept { return running_; }
  /// The run control refused since the last accepted one (0: none), and why.
  unsigned refused_run_id() const noexcept { return refused_run_id_; }
  const std::string& refusal_reason() const noexcept { return refusal_reason_; }
  double loop_rate_hz() const noexcept { return options_.loop_rate_hz; }

  /// The id of a run started without a supervisor (the plant's --autostart), from the wall
  /// clock (`epoch_ms`: milliseconds since the epoch): new at every start (tenths of a second),
  /// above the supervisor's run ids, so that observer and controller see a restarted plant as a
  /// new run and join it instead of rejecting its first samples as duplicates.
  static unsigned live_run_id(long long epoch_ms) noexcept;

 private:
  Options options_;
  bool holds_ = false;
  bool running_ = false;
  unsigned run_id_ = 0;
  dds::Timing timing_ = dds::Timing::Realtime;
  long long prepared_ns_ = 0;
  bool prepared_once_ = false;
  unsigned refused_run_id_ = 0;
  std::string refusal_reason_;
};

}  // namespace aftc::app
