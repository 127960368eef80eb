#pragma once
// The clocks of the real-time loop. The injectable clock is core::Clock (in core because
// core::RealtimePlanner's thread runs on it too): core::steadyClock() for the programs, core::ManualClock for
// the tests. rt::Clock names the time line both count on, std::chrono::steady_clock, whose time points the
// stream health records and the watchdog use.

#include <chrono>

#include "conav/core/clock.hpp"

namespace conav::rt {

using Clock = std::chrono::steady_clock;
using core::ManualClock;
using core::seconds;
using core::steadyClock;
using core::toDuration;

}  // namespace conav::rt
