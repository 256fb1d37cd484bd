// OrderedOutbox: writes outside the node's lock, in order, one at a time, none left behind, and a
// thread that finds another one writing does not wait for it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <thread>
#include <vector>

#include "../../../components/common/ordered_outbox.hpp"

namespace {

using aftc::app::OrderedOutbox;

TEST(OrderedOutbox, ManyThreadsEveryMessageOnceInPushOrder) {
  std::pmr::unsynchronized_pool_resource pool;
  std::mutex node_mutex;
  OrderedOutbox<long> outbox(&pool);
  long next = 0;  // the order of the pushes (under the node's lock)
  std::vector<long> written;
  std::atomic<int> writing{0};
  std::atomic<bool> overlapped{false};
  auto write = [&](long& v) {
    if (writing.fetch_add(1) != 0) overlapped = true;
    written.push_back(v);
    if (v % 97 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));  // a slow write now and then
    writing.fetch_sub(1);
  };
  constexpr int kThreads = 4, kPerThread = 5000;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < kPerThread; ++i) {
        {
          std::lock_guard<std::mutex> lock(node_mutex);
          outbox.push_locked(next++);
        }
        outbox.flush(node_mutex, write);
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_FALSE(overlapped) << "two threads wrote at once";
  ASSERT_EQ(written.size(), static_cast<std::size_t>(kThreads * kPerThread)) << "a message was lost or written twice";
  for (std::size_t i = 0; i < written.size(); ++i) ASSERT_EQ(written[i], static_cast<long>(i)) << "out of order at " << i;
}

TEST(OrderedOutbox, AThreadNeverWaitsForAnotherOnesWrite) {
  std::pmr::unsynchronized_pool_resource pool;
  std::mutex node_mutex;
  OrderedOutbox<int> outbox(&pool);
  std::mutex gate_mutex;
  std::condition_variable gate_cv;
  bool release = false, first_in_write = false;
  std::vector<int> written;
  auto write = [&](int& v) {
    std::unique_lock<std::mutex> lock(gate_mutex);
    written.push_back(v);
    if (v == 1) {  // the first write blocks until released (a write waiting for the delivery thread)
      first_in_write = true;
      gate_cv.notify_all();
      gate_cv.wait(lock, [&] { return release; });
    }
  };
  {
    std::lock_guard<std::mutex> lock(node_mutex);
    outbox.push_locked(1);
  }
  std::thread blocked([&] { outbox.flush(node_mutex, write); });
  {
    std::unique_lock<std::mutex> lock(gate_mutex);
    gate_cv.wait(lock, [&] { return first_in_write; });
  }
  // Another thread (the delivery thread in a listener) queues and flushes: it returns at once,
  // its message left to the writing thread.
  {
    std::lock_guard<std::mutex> lock(node_mutex);
    outbox.push_locked(2);
  }
  outbox.flush(node_mutex, write);
  {
    std::lock_guard<std::mutex> lock(gate_mutex);
    EXPECT_EQ(written, std::vector<int>{1});
    release = true;
  }
  gate_cv.notify_all();
  blocked.join();
  EXPECT_EQ(written, (std::vector<int>{1, 2})) << "the writing thread takes what was queued meanwhile";
}

}  // namespace
