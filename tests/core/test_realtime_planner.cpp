// The real-time schedule: wait-free hand-over between the planner thread and
// the force loop. CI runs this file under ThreadSanitizer (scripts/test.sh).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "conav/core/nh_rrt_star.hpp"
#include "conav/core/obstacles.hpp"
#include "conav/core/realtime_planner.hpp"
#include "conav/core/triple_buffer.hpp"

using namespace conav::core;

TEST(TripleBuffer, ReaderSeesOnlyPublishedValuesNewestFirst) {
  TripleBuffer<int> b(-1);
  EXPECT_FALSE(b.update());
  EXPECT_EQ(b.front(), -1);
  b.back() = 1;
  b.publish();
  b.back() = 2;
  b.publish();
  EXPECT_TRUE(b.update());
  EXPECT_EQ(b.front(), 2);  // 1 was overwritten before it was read: newest wins
  EXPECT_FALSE(b.update());
  EXPECT_EQ(b.front(), 2);
  b.back() = 3;             // written but not published: invisible
  EXPECT_FALSE(b.update());
  EXPECT_EQ(b.front(), 2);
}

TEST(TripleBuffer, ConcurrentWriterAndReaderNeverTearOrGoBack) {
  struct Payload {
    std::uint64_t n = 0;
    std::uint64_t twice = 0;
    std::uint64_t pad[6] = {};
  };
  TripleBuffer<Payload> b;
  constexpr std::uint64_t kCount = 200000;
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= kCount; ++i) {
      Payload& p = b.back();
      p.n = i;
      for (auto& x : p.pad) x = i;
      p.twice = 2 * i;
      b.publish();
    }
  });
  std::uint64_t last = 0, fresh = 0;
  while (last < kCount) {
    if (!b.update()) continue;
    const Payload& p = b.front();
    ASSERT_EQ(p.twice, 2 * p.n) << "torn read";
    for (auto x : p.pad) ASSERT_EQ(x, p.n) << "torn read";
    ASSERT_GT(p.n, last) << "a fresh value must be newer than the last one";
    last = p.n;
    ++fresh;
  }
  writer.join();
  EXPECT_EQ(last, kCount);
  EXPECT_GT(fresh, 0u);
}

namespace {

// Drives the planner thread from a ~1 kHz loop and checks every path it hands over.
void expectPathsFromPublishedStates(Switch warm_start) {
  Params params;
  params.planner.warm_start = warm_start;
  NhRrtStarPlanner nh(params);
  const std::vector<Circle> obstacles{{Vec2(1.0, 0.0), 0.3}, {Vec2(1.5, 1.0), 0.25}};
  RealtimePlannerOptions opt;
  opt.budget_s = 0.01;
  RealtimePlanner rt(nh, params, obstacles, opt);
  EXPECT_EQ(rt.takeNewest(), nullptr) << "nothing planned before start";
  rt.start();
  ASSERT_TRUE(rt.running());

  // A force loop at ~1 kHz driving straight along +x; every published pose is
  // on the x axis at x = 0.001 k for an integer k.
  std::vector<PlanResult> received;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  for (int k = 0; received.size() < 5 && std::chrono::steady_clock::now() < deadline; ++k) {
    const Pose2 pose{0.001 * (k % 400), 0.0, 0.0};
    rt.publishState(pose, unicycleRate(pose, {1.0, 0.0}));
    if (const PlanResult* r = rt.takeNewest()) received.push_back(*r);
    std::this_thread::sleep_for(std::chrono::microseconds(1000));
  }
  rt.stop();
  EXPECT_FALSE(rt.running());
  ASSERT_GE(received.size(), 5u) << "the planner thread delivered fewer than 5 plans in 20 s";

  int found = 0;
  for (const PlanResult& r : received) {
    if (!r.found()) continue;
    ++found;
    const Pose2& q0 = r.path[0];
    EXPECT_EQ(q0.y, 0.0);
    EXPECT_NEAR(q0.x * 1000.0, std::round(q0.x * 1000.0), 1e-6) << "path does not start at a published state";
    // Algorithm 1 plans around the obstacles active at q_r (within the detection radius).
    std::vector<Circle> active;
    selectActive(q0.position(), obstacles, params.guidance.detection_radius, active);
    for (const Pose2& q : r.path.poses())
      for (const Circle& c : active) ASSERT_GE(distanceToEdge(q.position(), c), params.planner.lambda_sf_obs - 1e-9);
  }
  EXPECT_GE(found, 1);
  const std::uint64_t after_stop = rt.plansCompleted();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_EQ(rt.plansCompleted(), after_stop) << "the thread kept planning after stop()";
}

}  // namespace

TEST(RealtimePlanner, HandsOverPathsPlannedFromPublishedStates) { expectPathsFromPublishedStates(Switch::Off); }

// planner.warm_start: the thread seeds each plan with its own newest path; the paths still start at a published
// state and keep the safe distance.
TEST(RealtimePlanner, WarmStartedPlansStartAtPublishedStatesAndKeepTheSafeDistance) {
  expectPathsFromPublishedStates(Switch::On);
}

TEST(RealtimePlanner, ObstacleUpdatesReachThePlanner) {
  Params params;
  DirectRolloutPlanner direct(params);
  RealtimePlanner rt(direct, params, {}, {});
  rt.start();
  const Pose2 pose{0.0, 0.0, 0.0};
  // A wall of circles ahead blocks the direct rollout to q_g (1 m ahead at 1 m/s).
  rt.setObstacles({{Vec2(0.6, 0.0), 0.3}, {Vec2(0.6, 0.5), 0.3}, {Vec2(0.6, -0.5), 0.3}});
  const PlanResult* last = nullptr;
  PlanResult copy;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline) {
    rt.publishState(pose, unicycleRate(pose, {1.0, 0.0}));
    if ((last = rt.takeNewest()) != nullptr) {
      copy = *last;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  rt.stop();
  ASSERT_NE(last, nullptr);
  EXPECT_FALSE(copy.found()) << "the new obstacles were not used: " << toString(copy.status);
}
