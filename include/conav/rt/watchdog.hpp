// The safety watchdog of the hardware loop: guidance runs only while every
// stream has delivered a valid message within the age limit; otherwise the loop
// commands zero velocity and zero force, and it resumes only once fresh, valid
// data has returned on every stream. Pure logic over StreamHealth, one check
// per force-loop tick, no allocation.
#pragma once

#include <cstddef>
#include <cstdint>

#include "conav/rt/live_input.hpp"

namespace conav::rt {

enum class StreamFault {
  None,
  NoData,    ///< nothing received yet
  Stale,     ///< newest message older than the limit
  Invalid,   ///< newest message holds a non-finite or unusable value
};
const char* toString(StreamFault fault);

struct WatchdogVerdict {
  bool ok = false;          ///< every stream fresh and valid: guidance may run
  bool changed = false;     ///< ok differs from the previous check (trip or resume)
  int stream = -1;          ///< first faulty stream (index into the checked list), −1 if none
  StreamFault fault = StreamFault::NoData;
  double age_s = 0.0;       ///< that stream's age at this check (+inf before its first message)
};

class Watchdog {
 public:
  /// `max_age_s`: a stream whose newest message is older than this is stale (default 100 ms).
  explicit Watchdog(double max_age_s = 0.1);

  /// Judges `count` streams at `now`. A stream is healthy when it has received
  /// a message, the newest one is valid, and it arrived no more than
  /// max_age_s before `now`.
  const WatchdogVerdict& check(Clock::time_point now, const StreamHealth* const* streams, std::size_t count);

  const WatchdogVerdict& verdict() const { return verdict_; }
  double maxAge() const { return max_age_s_; }
  /// Transitions from ok to not ok so far.
  std::uint64_t trips() const { return trips_; }

 private:
  double max_age_s_;
  WatchdogVerdict verdict_;
  bool has_checked_ = false;
  std::uint64_t trips_ = 0;
};

}  // namespace conav::rt
