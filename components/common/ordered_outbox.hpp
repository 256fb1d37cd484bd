// Writes of a node outside its lock, in the order they were made.
//
// A node computes its output under its own lock (its listeners and its loop share the state)
// and must not call DataWriter::write() with that lock held: in a process that runs several
// nodes, the participant's delivery thread runs another node's listener, which waits for that
// node's lock, while a write() blocked on a full asynchronous history waits for the delivery
// thread (Fast DDS 2.9.1 drops the oldest sample under the delivery lock): a deadlock.
//
// So the node queues a copy under its lock (push_locked) and, once it has let go of the lock,
// calls flush(): one thread at a time writes, oldest first. A thread that finds another one
// writing leaves its samples to it (try-lock, it never waits), and that thread looks again after
// it is done, so nothing stays queued and no thread blocks on another's write.
#pragma once

#include <deque>
#include <memory_resource>
#include <mutex>

namespace aftc::app {

template <class Msg>
class OrderedOutbox {
 public:
  /// pool: the node's pool (guarded by the node's lock, like the queue).
  explicit OrderedOutbox(std::pmr::memory_resource* pool) : queue_(pool) {}

  /// Queues a copy of `m`; the node's lock must be held.
  void push_locked(const Msg& m) { queue_.push_back(m); }

  /// Writes everything queued, in order, with `write(const Msg&)`; called without the node's
  /// lock (`node_mutex`, taken here only to take each message off the queue).
  template <class Write>
  void flush(std::mutex& node_mutex, Write&& write) noexcept {
    for (;;) {
      std::unique_lock<std::mutex> writing(write_mutex_, std::try_to_lock);
      if (!writing.owns_lock()) return;  // the writing thread takes ours too (it looks again below)
      for (;;) {
        {
          std::lock_guard<std::mutex> lock(node_mutex);
          if (queue_.empty()) break;
          out_ = queue_.front();
          queue_.pop_front();
        }
        write(out_);
      }
      writing.unlock();
      std::lock_guard<std::mutex> lock(node_mutex);
      if (queue_.empty()) return;  // else queued by a thread that found us writing
    }
  }

 private:
  std::pmr::deque<Msg> queue_;  ///< guarded by the node's lock
  std::mutex write_mutex_;      ///< held by the one thread writing
  Msg out_{};                   ///< the message being written (guarded by write_mutex_)
};

}  // namespace aftc::app
