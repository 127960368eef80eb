// The one pacer of the wall-clock loops, on a manual clock: ticks on a fixed
// grid, late ticks caught up back to back or skipped with the phase kept, the
// backlog dropped past max_behind_s, and the timing figures.
#include "conav/rt/pacer.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

using namespace conav::rt;
using std::chrono::milliseconds;

namespace {

// Runs `ticks` ticks of `pacer` on a thread of `clock`; tick `stall_tick`'s work takes `stall` of the clock.
// Returns when every tick began.
std::vector<Clock::time_point> runTicks(ManualClock& clock, Pacer& pacer, int ticks, int stall_tick = 0,
                                        milliseconds stall = milliseconds(0)) {
  std::vector<Clock::time_point> wakes;
  clock.enter();
  std::thread loop([&] {
    pacer.start();
    for (int k = 1; k <= ticks; ++k) {
      wakes.push_back(pacer.wait());
      if (k == stall_tick) clock.sleepUntil(clock.now() + stall);
      pacer.done();
    }
    pacer.stop();
    clock.leave();
  });
  while (clock.runFor(std::chrono::seconds(1))) {
  }
  loop.join();
  return wakes;
}

PacerOptions every(double period_s, bool catch_up = true) {
  PacerOptions o;
  o.period_s = period_s;
  o.catch_up = catch_up;
  return o;
}

}  // namespace

TEST(Pacer, TicksEveryPeriodFromTheStart) {
  ManualClock clock;
  const Clock::time_point t0 = clock.now();
  Pacer pacer(clock, every(0.001));
  const auto wakes = runTicks(clock, pacer, 100);
  ASSERT_EQ(wakes.size(), 100u);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(wakes[k], t0 + milliseconds(k + 1)) << "tick " << k + 1;
  const PacerStats& st = pacer.stats();
  EXPECT_EQ(st.ticks, 100u);
  EXPECT_EQ(st.overruns, 0u);
  EXPECT_EQ(st.slips, 0u);
  EXPECT_EQ(st.lag.max(), 0.0);
  EXPECT_EQ(st.period.count(), 99u);
  EXPECT_NEAR(st.period.mean(), 1e-3, 1e-12);
  EXPECT_NEAR(st.jitter.max(), 0.0, 1e-12);
  EXPECT_NEAR(st.elapsedS(), 0.099, 1e-12);
  EXPECT_NEAR(st.rateHz(), 1000.0, 1e-6);
  EXPECT_EQ(pacer.scheduler(), "SCHED_OTHER");  // not asked for SCHED_FIFO
}

TEST(Pacer, CatchUpRunsTheLateTicksBackToBack) {
  ManualClock clock;
  const Clock::time_point t0 = clock.now();
  Pacer pacer(clock, every(0.001));
  const auto wakes = runTicks(clock, pacer, 20, 10, milliseconds(5));  // tick 10 ends at 15 ms
  for (int k = 11; k <= 15; ++k) EXPECT_EQ(wakes[k - 1], t0 + milliseconds(15)) << "tick " << k;
  for (int k = 16; k <= 20; ++k) EXPECT_EQ(wakes[k - 1], t0 + milliseconds(k)) << "tick " << k;
  const PacerStats& st = pacer.stats();
  EXPECT_EQ(st.overruns, 4u);  // ticks 10 … 13 ended more than a period after the next one was due
  EXPECT_EQ(st.slips, 0u);
  EXPECT_NEAR(st.lag_max_s, 4e-3, 1e-12);  // tick 11
  EXPECT_NEAR(st.compute.max(), 5e-3, 1e-12);
}

namespace {

// Tick 10 of a 1 kHz pacer stalls for `stall`: when ticks 11 and 12 start (after the pacer's start), and the
// late-tick figures.
struct Stalled {
  Clock::duration tick11, tick12;
  std::uint64_t overruns, slips;
};
Stalled stallTick10(bool catch_up, milliseconds stall) {
  ManualClock clock;
  const Clock::time_point t0 = clock.now();
  Pacer pacer(clock, every(0.001, catch_up));
  const auto wakes = runTicks(clock, pacer, 12, 10, stall);
  return {wakes[10] - t0, wakes[11] - t0, pacer.stats().overruns, pacer.stats().slips};
}

}  // namespace

TEST(Pacer, WithoutCatchUpTheLateTicksAreSkippedAndThePhaseKept) {
  const Stalled s = stallTick10(false, milliseconds(5));
  EXPECT_EQ(s.tick11, milliseconds(15));  // the ticks due at 11 … 14 ms are skipped
  EXPECT_EQ(s.tick12, milliseconds(16));
  EXPECT_EQ(s.overruns, 4u);
  EXPECT_EQ(s.slips, 0u);
}

TEST(Pacer, FarBehindItDropsTheBacklogAndReanchors) {
  const Stalled s = stallTick10(true, milliseconds(600));  // > max_behind_s = 0.5 s
  EXPECT_EQ(s.tick11, milliseconds(611));  // one period after the stall, not 600 ticks back to back
  EXPECT_EQ(s.tick12, milliseconds(612));
  EXPECT_EQ(s.slips, 1u);
}

TEST(Pacer, RestartAndANewPeriodStartFromNow) {
  ManualClock clock;
  const Clock::time_point t0 = clock.now();
  Pacer pacer(clock, every(0.001));
  clock.enter();
  std::vector<Clock::time_point> wakes;
  std::thread loop([&] {
    pacer.start();
    wakes.push_back(pacer.wait());
    pacer.done();
    clock.sleepUntil(clock.now() + milliseconds(50));  // paused
    pacer.setPeriod(0.004);                             // resumed at a quarter of the speed
    wakes.push_back(pacer.wait());
    pacer.done();
    wakes.push_back(pacer.wait());
    pacer.done();
    clock.leave();
  });
  while (clock.runFor(std::chrono::seconds(1))) {
  }
  loop.join();
  ASSERT_EQ(wakes.size(), 3u);
  EXPECT_EQ(wakes[0], t0 + milliseconds(1));
  EXPECT_EQ(wakes[1], t0 + milliseconds(55));
  EXPECT_EQ(wakes[2], t0 + milliseconds(59));
  EXPECT_EQ(pacer.stats().period.count(), 1u);  // the pause is no period
  EXPECT_EQ(pacer.stats().slips, 0u);
}

TEST(Pacer, UnpacedTicksNeverSleep) {
  ManualClock clock;
  const Clock::time_point t0 = clock.now();
  Pacer pacer(clock, every(0.0));
  EXPECT_FALSE(pacer.paced());
  pacer.start();
  for (int k = 0; k < 5; ++k) {  // on the test's own thread: a sleep here would never return
    EXPECT_EQ(pacer.wait(), t0);
    pacer.done();
  }
  EXPECT_EQ(pacer.stats().ticks, 5u);
  EXPECT_EQ(pacer.stats().lag.count(), 0u);
}

TEST(ManualClock, WakesItsSleepersInDeadlineOrderOneAtATime) {
  ManualClock clock;
  const Clock::time_point t0 = clock.now();
  std::vector<int> order;  // written by one woken thread at a time: the clock serialises them
  clock.enter();
  clock.enter();
  std::thread a([&] {
    clock.sleepUntil(t0 + milliseconds(3));
    order.push_back(3);
    clock.sleepUntil(t0 + milliseconds(5));
    order.push_back(5);
    clock.leave();
  });
  std::thread b([&] {
    clock.sleepUntil(t0 + milliseconds(4));
    order.push_back(4);
    clock.leave();
  });
  EXPECT_TRUE(clock.runUntil(t0 + milliseconds(4)));
  EXPECT_EQ(clock.now(), t0 + milliseconds(4));
  EXPECT_EQ(order, (std::vector<int>{3, 4}));
  EXPECT_FALSE(clock.runUntil(t0 + milliseconds(10)));  // both left
  a.join();
  b.join();
  EXPECT_EQ(order, (std::vector<int>{3, 4, 5}));
}

TEST(ManualClock, CancelWakesOnlyTheSleepersWhoseFlagIsSet) {
  ManualClock clock;
  const Clock::time_point t0 = clock.now();
  std::atomic<bool> stop_a{false}, stop_b{false};
  bool a_woke = false;
  clock.enter();
  clock.enter();
  std::thread a([&] {
    clock.sleepUntil(t0 + std::chrono::hours(1), &stop_a);
    a_woke = true;
    clock.leave();
  });
  std::thread b([&] {
    clock.sleepUntil(t0 + milliseconds(2), &stop_b);
    clock.leave();
  });
  ASSERT_TRUE(clock.waitIdle());
  EXPECT_EQ(clock.sleepers(), 2u);
  stop_a.store(true);
  clock.cancel();
  a.join();
  EXPECT_TRUE(a_woke);
  EXPECT_EQ(clock.now(), t0);  // cancelled, not by the clock moving
  EXPECT_FALSE(clock.runUntil(t0 + milliseconds(2)));
  b.join();
}
