#include "conav/core/clock.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <stdexcept>

namespace conav::core {

void SteadyClock::sleepUntil(time_point t, const std::atomic<bool>* /*cancel*/) {
  // An absolute deadline on CLOCK_MONOTONIC (what steady_clock reads on Linux), so that periods do not drift.
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000);
  ts.tv_nsec = static_cast<long>(ns % 1000000000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

Clock& steadyClock() {
  static SteadyClock clock;
  return clock;
}

ManualClock::ManualClock(time_point start) : now_(start) {}

Clock::time_point ManualClock::now() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return now_;
}

void ManualClock::sleepUntil(time_point t, const std::atomic<bool>* cancel) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (t <= now_ || (cancel != nullptr && cancel->load())) return;
  Sleeper s{t, order_++, cancel};
  sleepers_.push_back(&s);
  ++sleeping_;
  changed_.notify_all();
  // Whoever wakes this sleeper (runUntil, cancel) takes it off the list and counts it as running at once, so
  // that the test never sees the clock idle while a woken thread has yet to run.
  wake_.wait(lock, [&] { return s.released; });
}

void ManualClock::cancel() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = sleepers_.begin(); it != sleepers_.end();) {
    Sleeper* s = *it;
    if (s->cancel != nullptr && s->cancel->load()) {
      s->released = true;
      --sleeping_;
      it = sleepers_.erase(it);
    } else {
      ++it;
    }
  }
  wake_.notify_all();
  changed_.notify_all();
}

void ManualClock::enter() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++entered_;
  ever_entered_ = true;
}

void ManualClock::leave() {
  std::lock_guard<std::mutex> lock(mutex_);
  --entered_;
  changed_.notify_all();
}

std::size_t ManualClock::sleepers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sleepers_.size();
}

bool ManualClock::waitIdle(std::chrono::seconds wall_limit) {
  std::unique_lock<std::mutex> lock(mutex_);
  const bool settled =
      changed_.wait_for(lock, wall_limit, [&] { return idleLocked() || (ever_entered_ && entered_ == 0); });
  if (!settled) throw std::runtime_error("ManualClock: a thread on the clock neither slept nor left");
  return idleLocked();
}

bool ManualClock::runUntil(time_point t) {
  for (;;) {
    const bool alive = waitIdle();
    std::lock_guard<std::mutex> lock(mutex_);
    auto first = std::min_element(sleepers_.begin(), sleepers_.end(), [](const Sleeper* a, const Sleeper* b) {
      return a->deadline != b->deadline ? a->deadline < b->deadline : a->order < b->order;
    });
    if (!alive || first == sleepers_.end() || (*first)->deadline > t) {
      now_ = std::max(now_, t);
      return alive;
    }
    now_ = std::max(now_, (*first)->deadline);
    (*first)->released = true;
    --sleeping_;
    sleepers_.erase(first);
    wake_.notify_all();
  }
}

}  // namespace conav::core
