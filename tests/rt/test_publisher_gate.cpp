#include "conav/rt/publisher_gate.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace conav::rt;
using std::chrono::milliseconds;

TEST(PublisherGate, TheFirstPublisherIsTrustedAndASecondOneIsRefused) {
  PublisherGate gate("", 0.1);
  char why[200] = {};
  const Clock::time_point t0 = Clock::now();
  EXPECT_EQ(gate.admit("/vrpn_client_node", t0, why, sizeof why), PublisherGate::Verdict::Admit);
  EXPECT_EQ(gate.trusted(), "/vrpn_client_node");
  EXPECT_EQ(gate.admit("/sim_robot", t0 + milliseconds(5), why, sizeof why), PublisherGate::Verdict::Intruder);
  const std::string text = why;
  EXPECT_NE(text.find("/sim_robot"), std::string::npos) << text;
  EXPECT_NE(text.find("/vrpn_client_node"), std::string::npos) << text;
  // The trusted publisher's messages stay refused while the intruder spoke within the hold time ...
  EXPECT_EQ(gate.admit("/vrpn_client_node", t0 + milliseconds(50), why, sizeof why), PublisherGate::Verdict::Held);
  EXPECT_NE(std::string(why).find("/sim_robot"), std::string::npos);
  // ... and are admitted once it has been silent that long.
  EXPECT_EQ(gate.admit("/vrpn_client_node", t0 + milliseconds(106), why, sizeof why), PublisherGate::Verdict::Admit);
  EXPECT_EQ(gate.intruder(), "/sim_robot");
}

TEST(PublisherGate, ANamedPublisherIsTheOnlyOneAdmitted) {
  PublisherGate gate("/vrpn_client_node", 0.1);
  char why[200] = {};
  const Clock::time_point t0 = Clock::now();
  EXPECT_EQ(gate.admit("/someone_else", t0, why, sizeof why), PublisherGate::Verdict::Intruder);
  EXPECT_EQ(gate.trusted(), "/vrpn_client_node");
  EXPECT_EQ(gate.admit("/vrpn_client_node", t0 + milliseconds(200), why, sizeof why), PublisherGate::Verdict::Admit);
}
