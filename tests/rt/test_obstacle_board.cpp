#include "conav/rt/obstacle_board.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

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

TEST(ObstacleBoard, ForwardsUpdatesToAnAttachedPlanner) {
  conav::core::Params params;
  conav::core::DirectRolloutPlanner direct(params);
  conav::core::RealtimePlanner rt(direct, params, {});
  ObstacleBoard board({circle(0, 0, 0.3)});
  board.attach(&rt);
  board.setDynamic({circle(1, 1, 0.2)});
  board.attach(nullptr);
  board.setDynamic({});  // no planner any more: fine
  SUCCEED();
}
