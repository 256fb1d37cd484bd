// Writes of a node in the order they were made, never with the node's lock held, and — in a
// process of several nodes — never from inside a DDS callback.
//
// A node computes its output under its own lock (its listeners and its loop share the state).
// Two ways a write() could then hang the process (Fast DDS 2.9.1, both seen here):
//  - with the node's lock held: the participant's delivery thread runs another node's listener,
//    which waits for that lock, while the write, its asynchronous history full, waits for the
//    delivery thread;
//  - from a listener run by the delivery thread (aftc-node): the delivery thread holds its flow
//    controller's lock while it runs the callback, and a write there waits for the writer's lock,
//    which a receive thread holds while it waits for that flow controller (removing a change
//    acknowledged by a reader).
// So the node queues a copy under its lock (push) and the outbox writes it afterwards, oldest
// first, one write at a time:
//  - inline (one node per process): flush(), called once the node's lock is released, writes in
//    the calling thread; a thread that finds another one writing leaves its samples to it
//    (try-lock, it never waits) and that thread looks again after it is done;
//  - on a writer thread of its own (start_writer_thread, aftc-node): push wakes the thread, which
//    writes; flush() does nothing. One thread switch per sample, no write in any callback. On
//    destruction it writes what is still queued, then ends (destroy the outbox before its writer).
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory_resource>
#include <mutex>
#include <thread>
#include <utility>

namespace aftc::app {

template <class Msg>
class OrderedOutbox {
 public:
  using WriteFn = std::function<void(Msg&)>;

  /// write: the DataWriter call (noexcept in effect: Writer::write returns a status).
  explicit OrderedOutbox(WriteFn write) : write_(std::move(write)) {}
  ~OrderedOutbox() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      stopping_ = true;
    }
    queue_cv_.notify_all();
    if (stopping_hook_) stopping_hook_();
    thread_.join();
  }
  OrderedOutbox(const OrderedOutbox&) = delete;
  OrderedOutbox& operator=(const OrderedOutbox&) = delete;

  /// Writes from now on on a thread of its own (call once, before the first push).
  void start_writer_thread() {
    thread_ = std::thread([this] { writer_loop(); });
  }

  /// Test seam (never set in aftc): run by the destructor once it has told the writer thread to
  /// stop, before it waits for it (a test releases a blocked write there).
  void set_stopping_hook_for_test(std::function<void()> hook) { stopping_hook_ = std::move(hook); }

  /// Queues a copy of `m` (any locks of the caller may be held: this lock is a leaf).
  void push(const Msg& m) {
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      queue_.push_back(m);
    }
    if (thread_.joinable()) queue_cv_.notify_one();
  }

  /// Writes `m` now, in the calling thread, past the queue (for a node whose own loop thread
  /// writes: never in a callback, never under its lock).
  void write_now(Msg& m) noexcept { write_(m); }

  /// Inline: writes everything queued, in order; call it without the node's lock. With a writer
  /// thread: nothing to do.
  void flush() noexcept {
    if (thread_.joinable()) return;
    for (;;) {
      std::unique_lock<std::mutex> writing(write_mutex_, std::try_to_lock);
      if (!writing.owns_lock()) return;  // the writing thread takes ours too (it looks again below)
      while (pop(out_)) write_(out_);
      writing.unlock();
      std::lock_guard<std::mutex> lock(queue_mutex_);
      if (queue_.empty()) return;  // else queued by a thread that found us writing
    }
  }

 private:
  bool pop(Msg& m) {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    if (queue_.empty()) return false;
    m = queue_.front();
    queue_.pop_front();
    return true;
  }

  void writer_loop() {
    std::unique_lock<std::mutex> lock(queue_mutex_);
    for (;;) {
      queue_cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and everything queued is written
      out_ = queue_.front();
      queue_.pop_front();
      lock.unlock();
      write_(out_);
      lock.lock();
    }
  }

  WriteFn write_;
  std::mutex queue_mutex_;  ///< guards queue_, pool_ and stopping_; held for nothing else
  std::condition_variable queue_cv_;
  // After the first periods every push reuses a freed node: no allocation in the loop.
  std::pmr::unsynchronized_pool_resource pool_;
  std::pmr::deque<Msg> queue_{&pool_};
  bool stopping_ = false;
  std::mutex write_mutex_;  ///< inline: held by the one thread writing
  Msg out_{};               ///< the message being written (inline: under write_mutex_; else the writer thread's)
  std::thread thread_;
  std::function<void()> stopping_hook_;
};

}  // namespace aftc::app
