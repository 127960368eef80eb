#include "conav/rt/watchdog.hpp"

#include <limits>

namespace conav::rt {

const char* toString(StreamFault fault) {
  switch (fault) {
    case StreamFault::None: return "ok";
    case StreamFault::NoData: return "no data yet";
    case StreamFault::Stale: return "stale";
    case StreamFault::Invalid: return "invalid value";
  }
  return "unknown";
}

Watchdog::Watchdog(double max_age_s) : max_age_s_(max_age_s) {}

const WatchdogVerdict& Watchdog::check(Clock::time_point now, const StreamHealth* const* streams,
                                       std::size_t count) {
  const bool was_ok = verdict_.ok;
  WatchdogVerdict v;
  v.ok = true;
  v.fault = StreamFault::None;
  for (std::size_t i = 0; i < count && v.ok; ++i) {
    const StreamHealth& h = *streams[i];
    const double age = h.received ? std::chrono::duration<double>(now - h.last_receipt).count()
                                  : std::numeric_limits<double>::infinity();
    StreamFault fault = StreamFault::None;
    if (!h.received) fault = StreamFault::NoData;
    else if (!h.valid) fault = StreamFault::Invalid;
    else if (age > max_age_s_) fault = StreamFault::Stale;
    if (fault != StreamFault::None) {
      v.ok = false;
      v.stream = static_cast<int>(i);
      v.fault = fault;
      v.age_s = age;
    }
  }
  v.changed = has_checked_ ? v.ok != was_ok : v.ok;
  if (has_checked_ && was_ok && !v.ok) ++trips_;
  has_checked_ = true;
  verdict_ = v;
  return verdict_;
}

}  // namespace conav::rt
