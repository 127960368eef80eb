#include "conav/rt/obstacle_board.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "conav/core/local_planner.hpp"

using namespace conav::rt;
using conav::core::Circle;

namespace {
Circle circle(double x, double y, double r) {
  Circle c;
  c.center = conav::core::Vec2(x, y);
  c.radius = r;
  return c;
}
}  // namespace

TEST(ObstacleBoard, FixedPlusTheNewestTopicSet) {
  ObstacleBoard board({circle(0, 0, 0.3)});
  EXPECT_FALSE(board.refresh());
  ASSERT_EQ(board.current().size(), 1u);
  board.setDynamic({circle(1, 0, 0.2), circle(2, 0, 0.2)});
  EXPECT_EQ(board.current().size(), 1u);  // not before refresh()
  EXPECT_TRUE(board.refresh());
  ASSERT_EQ(board.current().size(), 3u);
  EXPECT_EQ(board.current()[2].center.x(), 2.0);
  board.setDynamic({});
  EXPECT_TRUE(board.refresh());
  EXPECT_EQ(board.current().size(), 1u);
  EXPECT_EQ(board.updates(), 2u);
}

TEST(ObstacleBoard, AReaderAlwaysSeesAWholeSet) {
  ObstacleBoard board({});
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (int n = 0; !stop.load(); n = (n + 1) % 20) {
      std::vector<Circle> set(static_cast<std::size_t>(n), circle(n, n, 0.1));
      board.setDynamic(set);
    }
  });
  for (int i = 0; i < 20000; ++i) {
    board.refresh();
    const auto& c = board.current();
    for (const Circle& o : c) ASSERT_EQ(o.center.x(), static_cast<double>(c.size()));
  }
  stop.store(true);
  writer.join();
}

namespace {

// A planner that records the obstacles of every request it gets (on the real-time planner's thread) and wakes
// the test waiting for them.
class ObstacleRecorder final : public conav::core::LocalPlanner {
 public:
  conav::core::PlanResult plan(const conav::core::PlanRequest& request, const conav::core::PlanBudget&) override {
    std::lock_guard<std::mutex> lock(mutex_);
    seen_.emplace_back(request.obstacles.begin(), request.obstacles.end());
    arrived_.notify_all();
    return {};
  }
  const char* name() const override { return "recorder"; }
  /// The obstacles of the n-th request (1-based), once it has come; the bound only ends a broken run.
  std::vector<Circle> request(std::size_t n) {
    std::unique_lock<std::mutex> lock(mutex_);
    arrived_.wait_for(lock, std::chrono::seconds(30), [&] { return seen_.size() >= n; });
    return seen_.size() >= n ? seen_[n - 1] : std::vector<Circle>{};
  }

 private:
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::vector<std::vector<Circle>> seen_;
};

std::vector<std::pair<double, double>> centres(const std::vector<Circle>& circles) {
  std::vector<std::pair<double, double>> out;
  for (const Circle& c : circles) out.emplace_back(c.center.x(), c.center.y());
  return out;
}

}  // namespace

// The real-time planner plans with what the board forwarded: the set at attach(), every update after it, and
// nothing after attach(nullptr). Each plan starts from a newly published state, so the n-th plan sees what the
// board had forwarded before the n-th state.
TEST(ObstacleBoard, ForwardsUpdatesToAnAttachedPlanner) {
  conav::core::Params params;
  ObstacleRecorder recorder;
  conav::core::RealtimePlanner rt(recorder, params, {});  // built without obstacles
  ObstacleBoard board({circle(0, 0, 0.3)});
  board.attach(&rt);
  rt.start();
  const conav::core::Pose2 near_both{0.5, 0.5, 0.0};  // within detection_radius of both circles
  using Centres = std::vector<std::pair<double, double>>;

  rt.publishState(near_both, {});
  EXPECT_EQ(centres(recorder.request(1)), (Centres{{0.0, 0.0}}));  // the fixed set, forwarded at attach()

  board.setDynamic({circle(1, 1, 0.2)});
  rt.publishState(near_both, {});
  const std::vector<Circle> updated = recorder.request(2);
  EXPECT_EQ(centres(updated), (Centres{{0.0, 0.0}, {1.0, 1.0}}));
  ASSERT_EQ(updated.size(), 2u);
  EXPECT_EQ(updated[1].radius, 0.2);

  board.attach(nullptr);
  board.setDynamic({});  // no planner any more: the board changes, the planner keeps the last set
  EXPECT_TRUE(board.refresh());
  EXPECT_EQ(board.current().size(), 1u);
  rt.publishState(near_both, {});
  EXPECT_EQ(centres(recorder.request(3)), (Centres{{0.0, 0.0}, {1.0, 1.0}}));
  rt.stop();
}
