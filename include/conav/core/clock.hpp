#pragma once
// The clock the real-time parts run on, injectable so that their tests are deterministic: the steady wall
// clock for the programs, a manual clock for the tests. It lives in core because core::RealtimePlanner's
// thread paces itself on it (core cannot depend on rt); conav/rt/clock.hpp re-exports it for rt and the viewer.
//
// The manual clock runs the threads that use it as a discrete-event simulation: a thread that sleeps on it
// blocks until the test moves time past its deadline, and the test moves time only while every thread on the
// clock sleeps, waking one sleeper at a time (earliest deadline first). What those threads do then depends
// on the order of their deadlines, never on how fast the machine is.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

namespace conav::core {

class Clock {
 public:
  /// Both clocks count on the steady clock's time line, so their time points mix with std::chrono's.
  using time_point = std::chrono::steady_clock::time_point;
  using duration = std::chrono::steady_clock::duration;

  virtual ~Clock() = default;
  virtual time_point now() const = 0;
  /// Returns once now() ≥ `t`; at once if `t` has passed. Returns earlier when `cancel` is given, is true, and
  /// cancel() was called after it was set (a stop request).
  virtual void sleepUntil(time_point t, const std::atomic<bool>* cancel = nullptr) = 0;
  /// Wakes the sleepers whose cancel flag is set (call after setting it). The steady clock's sleeps last at
  /// most a period, so it has nothing to do.
  virtual void cancel() {}
  /// A thread that sleeps on this clock enters before it starts (call on the thread that creates it) and
  /// leaves when it ends: the manual clock waits for the threads that entered. No-ops on the steady clock.
  virtual void enter() {}
  virtual void leave() {}
};

/// The calling thread sleeps on `clock` while the guard lives (Clock::enter and leave).
class ClockThread {
 public:
  explicit ClockThread(Clock& clock) : clock_(clock) { clock_.enter(); }
  ~ClockThread() { clock_.leave(); }
  ClockThread(const ClockThread&) = delete;
  ClockThread& operator=(const ClockThread&) = delete;

 private:
  Clock& clock_;
};

/// Seconds between two time points.
inline double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
/// `s` seconds as a Clock::duration (to the nearest nanosecond, so that k periods of 1 ms are k ms exactly).
inline Clock::duration toDuration(double s) {
  return std::chrono::round<Clock::duration>(std::chrono::duration<double>(s));
}

/// The steady wall clock: std::chrono::steady_clock, sleeping to absolute deadlines on CLOCK_MONOTONIC.
class SteadyClock final : public Clock {
 public:
  time_point now() const override { return std::chrono::steady_clock::now(); }
  void sleepUntil(time_point t, const std::atomic<bool>* cancel = nullptr) override;
};

/// The process's one steady clock (what a component uses when it is given no clock).
Clock& steadyClock();

/// A clock that moves only when a test moves it (see the file's comment).
class ManualClock final : public Clock {
 public:
  /// Time starts at `start` (an arbitrary fixed point, so that runs repeat exactly).
  explicit ManualClock(time_point start = time_point(std::chrono::hours(1)));

  time_point now() const override;
  void sleepUntil(time_point t, const std::atomic<bool>* cancel = nullptr) override;
  void cancel() override;
  void enter() override;
  void leave() override;

  // ---- the test's side ---------------------------------------------------------------
  /// Blocks until every thread that entered sleeps (true) or none is left after one entered (false).
  /// A thread that never sleeps nor leaves within `wall_limit` is a bug in the code under test: throws.
  bool waitIdle(std::chrono::seconds wall_limit = std::chrono::seconds(120));
  /// Runs the threads until each one sleeps past `t`, waking them one at a time in deadline order; now() is
  /// `t` afterwards. False when no thread is left.
  bool runUntil(time_point t);
  bool runFor(duration d) { return runUntil(now() + d); }
  /// Runs in steps of `step` until `done()` holds while the threads are idle, or `limit` of clock time passed.
  template <class Pred>
  bool runUntilTrue(Pred done, duration step, duration limit) {
    const time_point end = now() + limit;
    for (;;) {
      const bool alive = waitIdle();
      if (done()) return true;
      if (!alive || now() >= end) return false;
      runUntil(now() + step);
    }
  }
  /// Threads that sleep on the clock now.
  std::size_t sleepers() const;

 private:
  struct Sleeper {
    time_point deadline;
    std::uint64_t order;     // ties: the first to fall asleep wakes first
    const std::atomic<bool>* cancel;
    bool released = false;
  };
  bool idleLocked() const { return sleeping_ == entered_ && sleeping_ > 0; }

  mutable std::mutex mutex_;
  std::condition_variable wake_;     // sleepers wait on it
  std::condition_variable changed_;  // the test waits on it
  time_point now_;
  std::vector<Sleeper*> sleepers_;
  std::uint64_t order_ = 0;
  std::size_t entered_ = 0, sleeping_ = 0;
  bool ever_entered_ = false;
};

}  // namespace conav::core
