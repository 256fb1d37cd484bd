#include "runner.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include "aftc/dds/participant.hpp"

namespace aftc::app {

Runner::Runner(const std::atomic<bool>& stop, double idle_poll_s)
    : stop_(stop), idle_poll_ns_(static_cast<long long>(idle_poll_s * 1e9)) {
  wait_set_.attach_condition(guard_);
  triggered_.reserve(16);
}

Runner::~Runner() {
  for (auto& unwatch : unwatch_) unwatch();
  wait_set_.detach_condition(guard_);
}

void Runner::add(RunnerClient& client) { clients_.push_back(&client); }

long long Runner::poll_until_quiet() {
  long long next_ns = 0;
  for (bool progressed = true; progressed && !stop_.load(std::memory_order_relaxed);) {
    progressed = false;
    next_ns = 0;
    for (auto* c : clients_) {
      const PollResult r = c->poll(dds::monotonic_ns());
      ++polls_;
      progressed = progressed || r.progressed;
      if (r.next_ns > 0) next_ns = next_ns == 0 ? r.next_ns : std::min(next_ns, r.next_ns);
    }
  }
  return next_ns;
}

int Runner::run() {
  while (!stop_.load()) {
    guard_.set_trigger_value(false);  // before the polls: a sample arriving during them triggers it again
    const long long next_ns = poll_until_quiet();
    if (stop_.load()) break;
    const long long now = dds::monotonic_ns();
    long long wait_ns = idle_poll_ns_;
    if (next_ns > 0) wait_ns = std::clamp(next_ns - now, 0LL, idle_poll_ns_);
    if (wait_ns <= 0) continue;
    ++waits_;
    wait_set_.wait(triggered_, eprosima::fastrtps::Duration_t(static_cast<int32_t>(wait_ns / 1000000000LL),
                                                               static_cast<uint32_t>(wait_ns % 1000000000LL)));
  }
  for (auto* c : clients_) c->stopping();
  return 0;
}

bool apply_thread_priority(int priority) {
  if (priority <= 0) return false;
  sched_param p{};
  p.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  if (rc != 0) {
    spdlog::warn("SCHED_FIFO priority {} refused ({}): the loop runs with normal scheduling", priority, std::strerror(rc));
    return false;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) spdlog::warn("mlockall failed ({})", std::strerror(errno));
  spdlog::info("loop thread at SCHED_FIFO priority {} (DDS threads at normal scheduling)", priority);
  return true;
}

}  // namespace aftc::app
