#include "conav/rt/publisher_gate.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace conav::rt;
using std::chrono::milliseconds;

namespace {

/// A gate trusting `trusted` (empty: the first publisher heard) with a 0.1 s hold, asked `ms` after t0.
struct Gate {
  explicit Gate(const char* trusted) : gate(trusted, 0.1) {}
  PublisherGate::Verdict admit(const char* who, int ms) {
    return gate.admit(who, t0 + milliseconds(ms), why, sizeof why);
  }
  PublisherGate gate;
  char why[200] = {};
  const Clock::time_point t0 = Clock::now();
};

}  // namespace

TEST(PublisherGate, TheFirstPublisherIsTrustedAndASecondOneIsRefused) {
  Gate g("");
  EXPECT_EQ(g.admit("/vrpn_client_node", 0), PublisherGate::Verdict::Admit);
  EXPECT_EQ(g.gate.trusted(), "/vrpn_client_node");
  EXPECT_EQ(g.admit("/sim_robot", 5), PublisherGate::Verdict::Intruder);
  const std::string text = g.why;
  EXPECT_NE(text.find("/sim_robot"), std::string::npos) << text;
  EXPECT_NE(text.find("/vrpn_client_node"), std::string::npos) << text;
  // The trusted publisher's messages stay refused while the intruder spoke within the hold time ...
  EXPECT_EQ(g.admit("/vrpn_client_node", 50), PublisherGate::Verdict::Held);
  EXPECT_NE(std::string(g.why).find("/sim_robot"), std::string::npos);
  // ... and are admitted once it has been silent that long.
  EXPECT_EQ(g.admit("/vrpn_client_node", 106), PublisherGate::Verdict::Admit);
  EXPECT_EQ(g.gate.intruder(), "/sim_robot");
}

TEST(PublisherGate, ANamedPublisherIsTheOnlyOneAdmitted) {
  Gate g("/vrpn_client_node");
  EXPECT_EQ(g.admit("/someone_else", 0), PublisherGate::Verdict::Intruder);
  EXPECT_EQ(g.gate.trusted(), "/vrpn_client_node");
  EXPECT_EQ(g.admit("/vrpn_client_node", 200), PublisherGate::Verdict::Admit);
}
