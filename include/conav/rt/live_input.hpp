// A live measurement stream the real-time loop depends on (the robot pose from
// motion capture, the stylus pose from the haptic device), seen from the loop:
// poll() takes the newest message without waiting and says how healthy the
// stream is, which is all the watchdog needs. ROS-free, so the runner and the
// watchdog are testable without a master.
#pragma once

#include <cstdint>
#include <cstring>

#include "conav/rt/clock.hpp"

namespace conav::rt {

struct StreamHealth {
  bool received = false;          ///< at least one message arrived
  bool valid = true;              ///< the newest message holds only finite, usable values
  Clock::time_point last_receipt; ///< when the newest message arrived (this machine's steady clock)
  std::uint64_t messages = 0;     ///< messages so far
  std::uint64_t invalid_messages = 0;
  char detail[160] = {};          ///< for an invalid newest message: what was wrong with it
};

/// Folds the bookkeeping of the newest sample a subscriber callback published
/// (its `sequence`, `receipt`, `messages`, `valid`, `invalid` count and
/// `detail`) into `health`. Returns false when that sample was folded already.
/// A sample is invalid when it is, or when an invalid one arrived since the
/// last fold even if a valid one has superseded it: no bad sample goes unnoticed.
template <class Sample>
bool foldSample(const Sample& s, std::uint64_t& seen_sequence, StreamHealth& health) {
  if (s.sequence == seen_sequence) return false;
  seen_sequence = s.sequence;
  health.received = true;
  health.last_receipt = s.receipt;
  health.messages = s.messages;
  health.valid = s.valid && s.invalid == health.invalid_messages;
  health.invalid_messages = s.invalid;
  if (!health.valid) std::memcpy(health.detail, s.detail, sizeof health.detail);
  return true;
}

class LiveInput {
 public:
  virtual ~LiveInput() = default;
  /// "pose 'robot/pose'", for messages.
  virtual const char* streamName() const = 0;
  /// Loop thread only: takes the newest message (wait-free, no allocation) and
  /// returns the stream's health; the owner's state (plant pose, stylus
  /// position) reflects that message afterwards. An invalid message leaves the
  /// last valid value in place.
  virtual const StreamHealth& poll() = 0;
};

}  // namespace conav::rt
