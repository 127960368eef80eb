#include "conav/rt/publisher_gate.hpp"

#include <cstdio>
#include <utility>

#include "conav/rt/timing.hpp"

namespace conav::rt {

PublisherGate::PublisherGate(std::string trusted, double hold_s) : trusted_(std::move(trusted)), hold_s_(hold_s) {}

PublisherGate::Verdict PublisherGate::admit(const std::string& publisher, Clock::time_point receipt, char* why,
                                            std::size_t why_size) {
  if (trusted_.empty()) trusted_ = publisher;  // the first publisher seen
  if (publisher != trusted_) {
    intruder_ = publisher;
    intruder_last_ = receipt;
    intruder_seen_ = true;
    std::snprintf(why, why_size, "a second publisher, %s, is publishing on it (trusted: %s)", publisher.c_str(),
                  trusted_.c_str());
    return Verdict::Intruder;
  }
  if (intruder_seen_ && seconds(receipt - intruder_last_) < hold_s_) {
    std::snprintf(why, why_size, "a second publisher, %s, published %.0f ms ago (trusted: %s)", intruder_.c_str(),
                  seconds(receipt - intruder_last_) * 1e3, trusted_.c_str());
    return Verdict::Held;
  }
  return Verdict::Admit;
}

}  // namespace conav::rt
