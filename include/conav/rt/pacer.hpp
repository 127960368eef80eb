#pragma once
// The one pacer of the wall-clock loops (conav-ros's force loop, conav-view's): a tick every period on an
// injectable clock, SCHED_FIFO for the loop's thread when asked, the rule for late ticks, and the loop's
// timing figures. Ticks are due at anchor + k·period (no drift). A late tick is followed either by the missed
// ticks back to back (catch-up: a simulated plant keeps its sim time with the wall clock) or, for hardware,
// by skipping them with the phase kept; caught up more than max_behind_s behind (the machine stalled), the
// loop drops the backlog and re-anchors. Per tick: wait() → the tick's work → done(). No allocation after
// construction.

#include <atomic>
#include <cstdint>
#include <string>

#include "conav/rt/clock.hpp"
#include "conav/rt/timing.hpp"

namespace conav::rt {

struct PacerOptions {
  double period_s = 0.001;        ///< time between ticks; ≤ 0: unpaced (back to back, no lag figures)
  bool catch_up = true;           ///< late ticks run back to back (false: skipped, the phase kept)
  double max_behind_s = 0.5;      ///< catch-up: further behind than this, the backlog is dropped
  int rt_priority = 0;            ///< SCHED_FIFO priority for the loop's thread (0: leave the scheduler alone)
  double histogram_resolution_s = 1e-6, histogram_range_s = 0.05;  ///< the timing histograms' bins
};

struct PacerStats {
  std::uint64_t ticks = 0;        ///< ticks so far
  std::uint64_t overruns = 0;     ///< ticks whose work ended more than a period after the next one was due
  std::uint64_t slips = 0;        ///< backlogs dropped (catch-up more than max_behind_s behind)
  Histogram period, jitter;       ///< time between consecutive tick starts, |period − nominal|
  Histogram lag;                  ///< tick start − its due time
  Histogram compute;              ///< tick start → done()
  double lag_max_s = 0.0;
  Clock::time_point first_wake, last_wake;
  /// First to last tick (s), and the ticks per second over it.
  double elapsedS() const { return ticks > 1 ? seconds(last_wake - first_wake) : 0.0; }
  double rateHz() const { return elapsedS() > 0.0 ? static_cast<double>(period.count()) / elapsedS() : 0.0; }
  PacerStats(double resolution_s, double range_s)
      : period(resolution_s, range_s), jitter(resolution_s, range_s), lag(resolution_s, range_s),
        compute(resolution_s, range_s) {}
};

class Pacer {
 public:
  explicit Pacer(core::Clock& clock, PacerOptions options = {});
  ~Pacer();
  Pacer(const Pacer&) = delete;
  Pacer& operator=(const Pacer&) = delete;

  /// On the loop's thread, before the first tick: SCHED_FIFO if asked (scheduler() says what it got), and the
  /// first tick due one period from now.
  void start();
  /// Back to SCHED_OTHER if start() set SCHED_FIFO (also on destruction).
  void stop();
  /// The next tick is due one period from now (a resume after a pause; a new period).
  void restart();
  void setPeriod(double period_s);

  /// Sleeps until the next tick is due (at once when it is overdue or unpaced) and returns the tick's start.
  /// Returns early when `cancel` is set and the clock's cancel() was called.
  Clock::time_point wait(const std::atomic<bool>* cancel = nullptr);
  /// The tick's work is done: its compute time, and when the next tick is due.
  void done();

  const PacerStats& stats() const { return stats_; }
  core::Clock& clock() const { return clock_; }
  bool paced() const { return period_s_ > 0.0; }
  /// "SCHED_FIFO 80", "SCHED_OTHER"; refusal(): why SCHED_FIFO was refused (empty: it was not).
  const std::string& scheduler() const { return scheduler_; }
  const std::string& refusal() const { return refusal_; }

 private:
  Clock::time_point due(std::uint64_t k) const { return anchor_ + toDuration(static_cast<double>(k) * period_s_); }

  core::Clock& clock_;
  PacerOptions options_;
  double period_s_;
  Clock::time_point anchor_;
  std::uint64_t n_ = 0;           // ticks since the anchor: the next one is due at anchor + (n + 1)·period
  Clock::time_point wake_, prev_wake_;
  bool has_prev_ = false;
  bool fifo_ = false;
  std::string scheduler_ = "SCHED_OTHER", refusal_;
  PacerStats stats_;
};

}  // namespace conav::rt
