// A live measurement stream the real-time loop depends on (the robot pose from
// motion capture, the stylus pose from the haptic device), seen from the loop:
// poll() takes the newest message without waiting and says how healthy the
// stream is, which is all the watchdog needs. ROS-free, so the runner and the
// watchdog are testable without a master.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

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

/// The callback's side of foldSample: writes the stream's counters and the newest fault into `s`, the
/// sample about to be published, and numbers it (`sequence` counts the published samples).
template <class Sample>
void stampSample(Sample& s, std::uint64_t& sequence, std::uint64_t messages, std::uint64_t invalid,
                 const char* detail) {
  std::memcpy(s.detail, detail, sizeof s.detail);
  s.sequence = ++sequence;
  s.messages = messages;
  s.invalid = invalid;
}

/// Loop thread: takes the newest sample `buffer` published and folds it into `health`; returns it when it is
/// new, nullptr when nothing arrived since the last call.
template <class Buffer>
auto takeNewSample(Buffer& buffer, std::uint64_t& seen_sequence, StreamHealth& health)
    -> const std::remove_reference_t<decltype(buffer.front())>* {
  if (!buffer.update()) return nullptr;
  const auto& s = buffer.front();
  return foldSample(s, seen_sequence, health) ? &s : nullptr;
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
