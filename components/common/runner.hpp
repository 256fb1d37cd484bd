// The runner: one thread drives one or more nodes (plant, observer, controller).
//
// A node is a single-threaded object: its readers have no listener logic (samples wait in the
// reader), and its work is one call, poll(now): take what its readers hold, act on controls, step
// while its inputs are complete, write, publish its health; it returns whether it did anything and
// when it must be polled again at the latest (a real-time tick, a command budget, the health).
// The runner waits on a Fast DDS WaitSet for its guard condition, which every reader triggers when
// a sample arrives (its listener's only act) and wake() triggers from any thread, with a timeout at
// the nearest such time; it resets the guard and then polls every node until none makes progress
// (a sample that arrives meanwhile triggers the guard again: no wake-up is lost). Nodes of one process hand their messages over in this thread
// (local_topic.hpp): plant step -> observer -> controller -> plant without a thread switch. No node
// holds a mutex, and nothing is written from inside a DDS callback.
//
// --rt-priority applies to the runner thread only (apply_priority), not to Fast DDS's threads.
#pragma once

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>

#include <atomic>
#include <functional>
#include <vector>

namespace aftc::app {

/// What a node's poll did.
struct PollResult {
  bool progressed = false;  ///< it took, stepped or wrote something: poll everything again
  long long next_ns = 0;    ///< poll again at the latest then (CLOCK_MONOTONIC ns; 0: no time of its own)
};

/// A node, as the runner drives it (all calls in the runner's thread).
class RunnerClient {
 public:
  virtual ~RunnerClient() = default;
  /// Takes its inputs, acts on them, writes; never blocks, never throws.
  virtual PollResult poll(long long now_ns) noexcept = 0;
  /// The runner stops (last call): the node's health says stopping.
  virtual void stopping() noexcept = 0;
};

class Runner {
 public:
  /// Runs until `stop` is set. `idle_poll_s`: the longest wait without a condition or a time of
  /// a node (a stop flag set by a signal handler is seen within it).
  explicit Runner(const std::atomic<bool>& stop, double idle_poll_s = 0.02);
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  /// Wakes the runner when a sample reaches `reader` (a polled dds::Reader), until the runner
  /// is destroyed; the reader must outlive the runner or be destroyed after it stops.
  template <class Reader>
  void watch(Reader& reader) {
    reader.wake_on_data(&guard_);
    unwatch_.push_back([&reader] { reader.wake_on_data(nullptr); });
  }
  /// Drives `client` (polled in the order added); it must outlive run().
  void add(RunnerClient& client);
  /// Wakes the runner from any thread (not from a signal handler).
  void wake() noexcept { guard_.set_trigger_value(true); }
  /// Runs the loop until stop; then each client's stopping(). Returns 0.
  int run();
  /// Polls of clients and WaitSet waits so far (for the benchmarks' stage tables).
  unsigned long long polls() const noexcept { return polls_; }
  unsigned long long waits() const noexcept { return waits_; }

 private:
  /// Polls every client until none progresses; returns the earliest next_ns (0: none).
  long long poll_until_quiet();

  const std::atomic<bool>& stop_;
  long long idle_poll_ns_;
  eprosima::fastdds::dds::WaitSet wait_set_;
  eprosima::fastdds::dds::GuardCondition guard_;
  std::vector<std::function<void()>> unwatch_;
  std::vector<RunnerClient*> clients_;
  eprosima::fastdds::dds::ConditionSeq triggered_;
  unsigned long long polls_ = 0, waits_ = 0;
};

/// Runs `node` (it has attach(Runner&)) on a runner of its own until `stop`: a process of one node.
template <class Node>
int run_alone(Node& node, const std::atomic<bool>& stop) {
  Runner runner(stop);
  node.attach(runner);
  return runner.run();
}

/// Applies SCHED_FIFO `priority` (> 0) to the calling thread and locks memory; logs a warning and
/// carries on with normal scheduling if the system refuses. 0: nothing. True if applied.
bool apply_thread_priority(int priority);

}  // namespace aftc::app
