#include "conav/rt/spsc_queue.hpp"
#include "conav/rt/timing.hpp"

#include <gtest/gtest.h>

#include <thread>

using namespace conav::rt;

TEST(Histogram, PercentilesToWithinOneBin) {
  Histogram h(1e-6, 0.01);
  EXPECT_EQ(h.percentile(99), 0.0);
  for (int i = 1; i <= 1000; ++i) h.add(i * 1e-6);  // 1 µs … 1 ms
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_NEAR(h.percentile(50), 500e-6, 1.01e-6);
  EXPECT_NEAR(h.percentile(99), 990e-6, 1.01e-6);
  EXPECT_NEAR(h.max(), 1000e-6, 1e-12);
  EXPECT_NEAR(h.min(), 1e-6, 1e-12);
  EXPECT_NEAR(h.mean(), 500.5e-6, 1e-9);
  h.add(0.5);  // beyond the range: the overflow bin, exact maximum kept
  EXPECT_EQ(h.percentile(100), 0.5);
}

TEST(SleepUntil, WakesAtTheDeadlineNotBefore) {
  const auto t0 = Clock::now();
  const auto deadline = t0 + std::chrono::milliseconds(5);
  sleepUntil(deadline);
  EXPECT_GE(Clock::now(), deadline);
  sleepUntil(t0);  // in the past: returns at once
  EXPECT_LT(seconds(Clock::now() - deadline), 0.05);
}

TEST(SpscQueue, FifoBoundedAndCountsDrops) {
  SpscQueue<int> q(3);
  int v = 0;
  EXPECT_FALSE(q.pop(v));
  int pushed = 0;
  while (q.push(pushed)) ++pushed;
  EXPECT_GE(pushed, 3);
  EXPECT_EQ(q.dropped(), 1u);
  for (int i = 0; i < pushed; ++i) {
    ASSERT_TRUE(q.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(q.pop(v));
}

TEST(SpscQueue, TwoThreadsLoseNothingThatWasAccepted) {
  SpscQueue<long> q(64);
  constexpr long kN = 200000;
  long accepted_sum = 0, received_sum = 0, received = 0;
  std::atomic<bool> done{false};
  std::thread consumer([&] {
    long v;
    for (;;) {
      const bool finished = done.load();
      bool any = false;
      while (q.pop(v)) {
        received_sum += v;
        ++received;
        any = true;
      }
      if (finished && !any) return;
    }
  });
  for (long i = 1; i <= kN; ++i)
    if (q.push(i)) accepted_sum += i;
  done.store(true);
  consumer.join();
  EXPECT_EQ(received_sum, accepted_sum);
  EXPECT_EQ(static_cast<std::size_t>(received) + q.dropped(), static_cast<std::size_t>(kN));
}
