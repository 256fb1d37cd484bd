// OrderedOutbox: writes in push order, one at a time, none left behind; inline, a thread that
// finds another one writing does not wait for it; on a writer thread, push never writes itself,
// and what is still queued when the outbox goes is written before it goes.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <thread>
#include <vector>

#include "../../../components/common/ordered_outbox.hpp"

namespace {

using aftc::app::OrderedOutbox;

void push_from_threads(OrderedOutbox<long>& outbox, std::mutex& node_mutex, long& next, bool flush) {
  constexpr int kThreads = 4, kPerThread = 5000;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < kPerThread; ++i) {
        {
          std::lock_guard<std::mutex> lock(node_mutex);  // the order of computation: the node's lock
          outbox.push(next++);
        }
        if (flush) outbox.flush();
      }
    });
  }
  for (auto& th : threads) th.join();
}

struct Recorder {
  std::vector<long> written;
  std::atomic<int> writing{0};
  std::atomic<bool> overlapped{false};
  std::atomic<long> count{0};
  void write(long v) {
    if (writing.fetch_add(1) != 0) overlapped = true;
    written.push_back(v);
    if (v % 97 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));  // a slow write now and then
    writing.fetch_sub(1);
    ++count;
  }
  void expect_all_in_order(std::size_t n) const {
    EXPECT_FALSE(overlapped) << "two threads wrote at once";
    ASSERT_EQ(written.size(), n) << "a message was lost or written twice";
    for (std::size_t i = 0; i < written.size(); ++i) ASSERT_EQ(written[i], static_cast<long>(i)) << "out of order at " << i;
  }
};

TEST(OrderedOutbox, InlineManyThreadsEveryMessageOnceInPushOrder) {
  Recorder r;
  OrderedOutbox<long> outbox([&](long& v) { r.write(v); });
  std::mutex node_mutex;
  long next = 0;
  push_from_threads(outbox, node_mutex, next, true);
  r.expect_all_in_order(20000);
}

TEST(OrderedOutbox, WriterThreadEveryMessageOnceInPushOrderAndPushNeverWrites) {
  Recorder r;
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<bool> written_by_pusher{false};
  std::vector<std::thread::id> pushers;
  std::thread::id writer_thread{};
  OrderedOutbox<long> outbox([&](long& v) {
    if (writer_thread == std::thread::id{}) writer_thread = std::this_thread::get_id();
    if (std::this_thread::get_id() != writer_thread || std::this_thread::get_id() == caller) written_by_pusher = true;
    r.write(v);
  });
  outbox.start_writer_thread();
  std::mutex node_mutex;
  long next = 0;
  push_from_threads(outbox, node_mutex, next, true);  // flush() does nothing with a writer thread
  for (int i = 0; i < 2000 && r.count.load() < 20000; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_FALSE(written_by_pusher) << "a write ran outside the writer thread";
  r.expect_all_in_order(20000);
}

TEST(OrderedOutbox, InlineAThreadNeverWaitsForAnotherOnesWrite) {
  std::mutex gate_mutex;
  std::condition_variable gate_cv;
  bool release = false, first_in_write = false;
  std::vector<int> written;
  OrderedOutbox<int> outbox([&](int& v) {
    std::unique_lock<std::mutex> lock(gate_mutex);
    written.push_back(v);
    if (v == 1) {  // the first write blocks until released (a write waiting for the delivery thread)
      first_in_write = true;
      gate_cv.notify_all();
      gate_cv.wait(lock, [&] { return release; });
    }
  });
  outbox.push(1);
  std::thread blocked([&] { outbox.flush(); });
  {
    std::unique_lock<std::mutex> lock(gate_mutex);
    gate_cv.wait(lock, [&] { return first_in_write; });
  }
  // Another thread (the delivery thread in a listener) queues and flushes: it returns at once,
  // its message left to the writing thread.
  outbox.push(2);
  outbox.flush();
  {
    std::lock_guard<std::mutex> lock(gate_mutex);
    EXPECT_EQ(written, std::vector<int>{1});
    release = true;
  }
  gate_cv.notify_all();
  blocked.join();
  EXPECT_EQ(written, (std::vector<int>{1, 2})) << "the writing thread takes what was queued meanwhile";
}

TEST(OrderedOutbox, WriterThreadWritesWhatIsStillQueuedBeforeItGoes) {
  // Forced every run: the first write blocks until the destructor has told the writer thread
  // to stop (its stopping hook releases it), with 99 messages queued behind it.
  std::vector<int> written;
  std::mutex gate_mutex;
  std::condition_variable gate_cv;
  bool release = false, first_in_write = false, released_by_destructor = false;
  {
    OrderedOutbox<int> outbox([&](int& v) {
      std::unique_lock<std::mutex> lock(gate_mutex);
      if (v == 0) {
        first_in_write = true;
        gate_cv.notify_all();
        gate_cv.wait(lock, [&] { return release; });
      }
      written.push_back(v);
    });
    outbox.set_stopping_hook_for_test([&] {
      std::lock_guard<std::mutex> lock(gate_mutex);
      released_by_destructor = written.empty();  // the blocked write still holds everything
      release = true;
      gate_cv.notify_all();
    });
    outbox.start_writer_thread();
    for (int i = 0; i < 100; ++i) outbox.push(i);
    std::unique_lock<std::mutex> lock(gate_mutex);
    gate_cv.wait(lock, [&] { return first_in_write; });
  }  // destroyed with the write of 0 blocked and 1..99 queued
  EXPECT_TRUE(released_by_destructor) << "the write was not blocked when the destructor stopped the writer thread";
  std::vector<int> expected(100);
  for (int i = 0; i < 100; ++i) expected[i] = i;
  EXPECT_EQ(written, expected) << "messages queued at destruction were dropped";
}

}  // namespace
