// Who may drive the robot. ROS 1 has no authentication: any node on the lab's
// network can publish on the pose, stylus or obstacles topic, and a simulated
// robot left running publishes on the same pose topic as the motion capture.
// A PublisherGate per input stream admits messages from one publisher only:
// the one it was told to trust, or else the first one seen. A message from any
// other publisher is refused and makes the stream invalid (the watchdog then
// stops the robot and the force) until that publisher has been silent for the
// hold time. ROS-free: the ROS callbacks hand it the message's caller id.
#pragma once

#include <cstddef>
#include <string>

#include "conav/rt/live_input.hpp"

namespace conav::rt {

class PublisherGate {
 public:
  enum class Verdict {
    Admit,     ///< the trusted publisher, and no intruder within the hold time
    Intruder,  ///< another publisher: refuse this message
    Held,      ///< the trusted publisher, but an intruder spoke within the hold time: refuse it too
  };

  /// `trusted`: the publisher's node name ("/vrpn_client_node"); empty: the first one seen.
  /// `hold_s`: how long an intruder keeps the stream invalid after its last message.
  explicit PublisherGate(std::string trusted = "", double hold_s = 0.1);

  /// Callback thread only. `why` gets a message naming both publishers when the verdict is not Admit.
  Verdict admit(const std::string& publisher, Clock::time_point receipt, char* why, std::size_t why_size);

  const std::string& trusted() const { return trusted_; }
  const std::string& intruder() const { return intruder_; }

 private:
  std::string trusted_;
  double hold_s_;
  std::string intruder_;
  Clock::time_point intruder_last_{};
  bool intruder_seen_ = false;
};

}  // namespace conav::rt
