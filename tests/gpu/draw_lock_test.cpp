// The draw lock (gpu/draw_lock.h) serves threads in the order they came: a holder that unlocks
// and locks again at once (the render worker between two bands) queues behind a thread already
// waiting (the UI's next frame). No GL needed.
#include "gpu/draw_lock.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

using namespace ctvdb;

namespace {

void waitUntilQueued(const gpu::DrawLock& lock, int n) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (lock.waiting() < n && std::chrono::steady_clock::now() < end) std::this_thread::yield();
  ASSERT_EQ(lock.waiting(), n);
}

TEST(DrawLock, AThreadWaitingGoesBeforeTheHolderLockingAgain) {
  gpu::DrawLock lock;
  std::vector<char> order;
  std::mutex orderMutex;
  auto record = [&](char who) {
    std::lock_guard<std::mutex> g(orderMutex);
    order.push_back(who);
  };
  lock.lock();  // the worker draws a band
  std::thread ui([&] {
    std::lock_guard<gpu::DrawLock> frame(lock);
    record('u');
  });
  waitUntilQueued(lock, 1);
  lock.unlock();
  lock.lock();  // the next band, at once
  record('w');
  lock.unlock();
  ui.join();
  EXPECT_EQ(order, (std::vector<char>{'u', 'w'}));
  EXPECT_EQ(lock.waiting(), 0);
}

TEST(DrawLock, ThreeThreadsInTheOrderTheyQueued) {
  gpu::DrawLock lock;
  std::vector<int> order;
  lock.lock();
  std::vector<std::thread> threads;
  for (int n = 0; n < 3; ++n) {
    threads.emplace_back([&, n] {
      std::lock_guard<gpu::DrawLock> g(lock);
      order.push_back(n);  // under the draw lock
    });
    waitUntilQueued(lock, n + 1);
  }
  lock.unlock();
  for (auto& t : threads) t.join();
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2}));
}

TEST(DrawLock, ExcludesWhileManyThreadsLockAndUnlock) {
  gpu::DrawLock lock;
  std::atomic<int> inside{0};
  int most = 0;
  long long count = 0;
  std::vector<std::thread> threads;
  for (int n = 0; n < 4; ++n)
    threads.emplace_back([&] {
      for (int i = 0; i < 2000; ++i) {
        std::lock_guard<gpu::DrawLock> g(lock);
        most = std::max(most, ++inside);
        ++count;
        --inside;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(most, 1);
  EXPECT_EQ(count, 8000);
}

TEST(DrawLock, YieldLetsAWaitingThreadInAndIsANoOpOtherwise) {
  gpu::DrawLock lock;
  EXPECT_FALSE(lock.yieldIfWaiting());  // not held: nothing (the batch CLI renders without the lock)
  lock.lock();
  EXPECT_FALSE(lock.yieldIfWaiting());  // held, nobody waiting: keeps it
  std::atomic<bool> uiDrew{false};
  std::thread ui([&] {
    std::lock_guard<gpu::DrawLock> frame(lock);
    uiDrew = true;
  });
  waitUntilQueued(lock, 1);
  EXPECT_FALSE(uiDrew.load());
  EXPECT_FALSE(lock.yieldIfWaiting(std::chrono::hours(1)));  // not held that long yet: keeps it
  EXPECT_FALSE(uiDrew.load());
  EXPECT_TRUE(lock.yieldIfWaiting(std::chrono::microseconds(0)));  // between two bricks of an upload
  EXPECT_TRUE(uiDrew.load());          // the UI had its turn before the upload went on
  EXPECT_FALSE(lock.yieldIfWaiting());
  ui.join();
  bool otherYielded = true;
  std::thread other([&] { otherYielded = lock.yieldIfWaiting(); });  // this thread holds it: not the other's to give
  other.join();
  EXPECT_FALSE(otherYielded);
  lock.unlock();
}

}  // namespace
