#include "conav/rt/watchdog.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace conav::rt;
using std::chrono::milliseconds;

namespace {

StreamHealth fresh(Clock::time_point at) {
  StreamHealth h;
  h.received = true;
  h.valid = true;
  h.last_receipt = at;
  h.messages = 1;
  return h;
}

}  // namespace

TEST(Watchdog, NotOkBeforeTheFirstMessage) {
  Watchdog w(0.1);
  StreamHealth h;
  const StreamHealth* s[] = {&h};
  const auto& v = w.check(Clock::now(), s, 1);
  EXPECT_FALSE(v.ok);
  EXPECT_FALSE(v.changed);  // it starts not ok: nothing changed
  EXPECT_EQ(v.fault, StreamFault::NoData);
  EXPECT_EQ(v.stream, 0);
  EXPECT_TRUE(std::isinf(v.age_s));
  EXPECT_EQ(w.trips(), 0u);
}

TEST(Watchdog, OkWhileFreshTripsWhenOlderThanTheLimitAndResumesOnFreshData) {
  Watchdog w(0.1);
  const auto t0 = Clock::now();
  StreamHealth h = fresh(t0);
  const StreamHealth* s[] = {&h};
  EXPECT_TRUE(w.check(t0 + milliseconds(1), s, 1).ok);
  EXPECT_TRUE(w.verdict().changed);
  EXPECT_TRUE(w.check(t0 + milliseconds(100), s, 1).ok);  // exactly at the limit: still fresh
  EXPECT_FALSE(w.verdict().changed);
  const auto& v = w.check(t0 + milliseconds(101), s, 1);
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(v.changed);
  EXPECT_EQ(v.fault, StreamFault::Stale);
  EXPECT_NEAR(v.age_s, 0.101, 1e-9);
  EXPECT_EQ(w.trips(), 1u);
  EXPECT_FALSE(w.check(t0 + milliseconds(150), s, 1).ok);  // stays tripped, no new trip
  EXPECT_FALSE(w.verdict().changed);
  EXPECT_EQ(w.trips(), 1u);
  h.last_receipt = t0 + milliseconds(151);  // a message arrives
  EXPECT_TRUE(w.check(t0 + milliseconds(152), s, 1).ok);
  EXPECT_TRUE(w.verdict().changed);
}

TEST(Watchdog, AnInvalidMessageTripsAtOnceAndOnlyAValidOneResumes) {
  Watchdog w(0.1);
  const auto t0 = Clock::now();
  StreamHealth h = fresh(t0);
  const StreamHealth* s[] = {&h};
  ASSERT_TRUE(w.check(t0, s, 1).ok);
  h.valid = false;  // fresh, but NaN
  const auto& v = w.check(t0 + milliseconds(1), s, 1);
  EXPECT_FALSE(v.ok);
  EXPECT_TRUE(v.changed);
  EXPECT_EQ(v.fault, StreamFault::Invalid);
  h.last_receipt = t0 + milliseconds(5);  // another invalid one: still tripped
  EXPECT_FALSE(w.check(t0 + milliseconds(6), s, 1).ok);
  h.valid = true;
  h.last_receipt = t0 + milliseconds(10);
  EXPECT_TRUE(w.check(t0 + milliseconds(11), s, 1).ok);
  EXPECT_EQ(w.trips(), 1u);
}

TEST(Watchdog, EveryStreamCountsAndTheFirstFaultyOneIsNamed) {
  Watchdog w(0.1);
  const auto t0 = Clock::now();
  StreamHealth pose = fresh(t0), stylus = fresh(t0);
  const StreamHealth* s[] = {&pose, &stylus};
  ASSERT_TRUE(w.check(t0 + milliseconds(50), s, 2).ok);
  stylus.last_receipt = t0 - milliseconds(200);
  const auto& v = w.check(t0 + milliseconds(60), s, 2);
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.stream, 1);
  EXPECT_EQ(v.fault, StreamFault::Stale);
  pose.valid = false;
  EXPECT_EQ(w.check(t0 + milliseconds(61), s, 2).stream, 0);
}

TEST(Watchdog, FaultNamesAreWords) {
  EXPECT_STREQ(toString(StreamFault::Stale), "stale");
  EXPECT_STREQ(toString(StreamFault::Invalid), "invalid value");
  EXPECT_STREQ(toString(StreamFault::NoData), "no data yet");
}
