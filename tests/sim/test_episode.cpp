#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "conav/core/kinematic_plant.hpp"
#include "conav/core/pilot.hpp"
#include "conav/sim/episode.hpp"
#include "conav/sim/logs.hpp"

using namespace conav;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

sim::EpisodeSummary runTo(const fs::path& dir, std::uint64_t seed, core::GuidanceMode mode = core::GuidanceMode::Proposed) {
  const core::Params params;
  const sim::Scenario scenario = sim::randomScenario(seed, params);
  core::KinematicPlant plant(params.robot.radius, scenario.obstacles);
  core::ReasonableHumanOperator op(params.pilot);
  core::DirectRolloutPlanner planner(params);
  sim::EpisodeOptions opt;
  opt.seed = seed;
  opt.mode = mode;
  sim::EpisodeRunner runner(params, plant, op, planner, scenario, opt);
  sim::prepareOutputDir(dir);
  sim::CsvLogWriter log(dir / "log.csv");
  runner.addObserver(&log);
  return runner.run();
}

}  // namespace

TEST(Episode, SameSeedSameLogByteForByte) {
  const fs::path a = fs::path(testing::TempDir()) / "conav_ep_a", b = fs::path(testing::TempDir()) / "conav_ep_b";
  const auto sa = runTo(a, 5), sb = runTo(b, 5);
  const std::string la = slurp(a / "log.csv"), lb = slurp(b / "log.csv");
  EXPECT_GT(la.size(), 1000u);
  EXPECT_EQ(la, lb);
  EXPECT_EQ(sa.steps, sb.steps);
  EXPECT_FALSE(fs::exists(a / "log.csv.partial"));
}

TEST(Episode, LogHasOneRowPerForceUpdate) {
  const fs::path d = fs::path(testing::TempDir()) / "conav_ep_rows";
  const auto s = runTo(d, 8);
  std::ifstream in(d / "log.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,x,y,theta,v_user,w_user,v_cmd,w_cmd,fc_v,fc_w,fo_v,fo_w,f_v,f_w,lambda_o,lambda_p,"
                         "goal_x,goal_y,goal_theta,path_len",
                         0),
            0u);
  std::int64_t rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, s.steps);
}

TEST(Episode, TerminatesAtTheGoalWithinStopDistance) {
  const auto s = runTo(fs::path(testing::TempDir()) / "conav_ep_goal", 3);
  ASSERT_TRUE(s.reached_goal) << sim::toString(s.outcome);
  EXPECT_LE(s.final_goal_distance, 0.25);
  EXPECT_GT(s.plans, 0);
  EXPECT_NEAR(s.duration_s, s.steps * 0.001, 1e-6);
}

TEST(Episode, WithoutGuidanceThePilotCanCollide) {
  // The pilot knows nothing of obstacles: over a few seeds, "none" must collide
  // somewhere, and f_c alone must prevent some of those collisions.
  int collisions_none = 0, collisions_guided = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const fs::path d = fs::path(testing::TempDir()) / ("conav_ep_none_" + std::to_string(seed));
    collisions_none += runTo(d, seed, core::GuidanceMode::None).collided ? 1 : 0;
    collisions_guided += runTo(d, seed, core::GuidanceMode::CollisionOnly).collided ? 1 : 0;
  }
  EXPECT_GT(collisions_none, 0);
  EXPECT_LT(collisions_guided, collisions_none);
  std::printf("collisions over 20 seeds: none %d, collision-only %d\n", collisions_none, collisions_guided);
}

TEST(Logs, SummaryJsonHasTheFields) {
  sim::EpisodeSummary s;
  s.reached_goal = true;
  s.min_obstacle_distance = 0.3;
  const std::string j = sim::summaryJson(s);
  for (const char* key : {"reached_goal", "collided", "min_obstacle_distance", "min_clearance",
                          "final_goal_distance", "duration_s", "steps", "plans", "plan_failures", "max_force",
                          "seed", "plant", "operator"})
    EXPECT_NE(j.find(std::string("\"") + key + "\""), std::string::npos) << key;
}

TEST(Logs, UnwritableOutputIsAClearError) {
  try {
    sim::prepareOutputDir("/proc/conav-cannot-write-here");
    FAIL() << "no error";
  } catch (const sim::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/conav-cannot-write-here"), std::string::npos);
  }
}
