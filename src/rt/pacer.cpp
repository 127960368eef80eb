#include "conav/rt/pacer.hpp"

#include <algorithm>
#include <cmath>

namespace conav::rt {

Pacer::Pacer(core::Clock& clock, PacerOptions options)
    : clock_(clock),
      options_(options),
      period_s_(options.period_s),
      stats_(options.histogram_resolution_s, options.histogram_range_s) {}

Pacer::~Pacer() { stop(); }

void Pacer::start() {
  if (options_.rt_priority > 0 && !fifo_) {
    refusal_ = setRealtimePriority(options_.rt_priority);
    fifo_ = refusal_.empty();
    if (fifo_) scheduler_ = "SCHED_FIFO " + std::to_string(options_.rt_priority);
  }
  restart();
}

void Pacer::stop() {
  if (fifo_) setNormalPriority();
  fifo_ = false;
}

void Pacer::restart() {
  anchor_ = clock_.now();
  n_ = 0;
  has_prev_ = false;  // the time across a pause is no period
}

void Pacer::setPeriod(double period_s) {
  period_s_ = period_s;
  restart();
}

Clock::time_point Pacer::wait(const std::atomic<bool>* cancel) {
  const Clock::time_point due_at = due(n_ + 1);
  if (paced()) clock_.sleepUntil(due_at, cancel);
  wake_ = clock_.now();
  if (paced()) {
    const double lag = seconds(wake_ - due_at);
    stats_.lag.add(lag);
    stats_.lag_max_s = std::max(stats_.lag_max_s, lag);
  }
  if (has_prev_) {
    const double p = seconds(wake_ - prev_wake_);
    stats_.period.add(p);
    stats_.jitter.add(std::abs(p - period_s_));
  }
  if (stats_.ticks == 0) stats_.first_wake = wake_;
  stats_.last_wake = prev_wake_ = wake_;
  has_prev_ = true;
  ++stats_.ticks;
  return wake_;
}

void Pacer::done() {
  const Clock::time_point end = clock_.now();
  stats_.compute.add(seconds(end - wake_));
  if (!paced()) return;
  ++n_;
  const auto period = toDuration(period_s_);
  if (options_.catch_up) {
    // The missed ticks run back to back (no sleep while the next one is overdue); far behind, the loop gives
    // up on the backlog and counts a slip.
    if (due(n_ + 1) + period <= end) ++stats_.overruns;
    if (seconds(end - due(n_ + 1)) > options_.max_behind_s) {
      anchor_ = end;
      n_ = 0;
      ++stats_.slips;
    }
  } else {
    while (due(n_ + 1) + period <= end) {  // late by more than a period: skip the missed ticks, keep the phase
      ++n_;
      ++stats_.overruns;
    }
  }
}

}  // namespace conav::rt
