// Both showcase scenarios need real guidance (the straight
// line from start to goal crosses an obstacle) and, on both plants with the
// pilot, reach the goal without collision, for planner seeds 1-5, and never
// come closer than Proposition 3's bound λ_a − ln((v_u + k)/k). The kinematic
// plant (eq. 8) is the model the proposition is proved for; the MuJoCo Jetbot
// brakes at a_max, and configs/paper.yaml's f_c measures from where it would
// stop (guidance.fc_reference: stopping_point), so it holds there as well.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "conav/config/params_yaml.hpp"
#include "conav/core/obstacles.hpp"
#include "conav/sim/episode.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/io/logs.hpp"

using namespace conav;

namespace {

struct Case {
  const char* scenario;
  const char* plant;
};

class Showcase : public ::testing::TestWithParam<Case> {};

bool segmentHitsCircle(const core::Vec2& a, const core::Vec2& b, const core::Circle& c) {
  const core::Vec2 ab = b - a;
  const double t = std::clamp((c.center - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - c.center).norm() < c.radius;
}

}  // namespace

TEST_P(Showcase, ReachesTheGoalWithoutCollisionForPlannerSeeds1To5) {
  io::EpisodeSpec spec;
  spec.params = config::loadParams(std::string(CONAV_SOURCE_DIR) + "/configs/paper.yaml");
  spec.scenario = io::loadScenario(std::string(CONAV_SOURCE_DIR) + "/configs/scenarios/" + GetParam().scenario + ".yaml",
                                    spec.params);
  spec.plant = io::parsePlant(GetParam().plant);
  bool blocked = false;
  for (const auto& c : spec.scenario.obstacles)
    blocked = blocked || segmentHitsCircle(spec.scenario.start.position(), spec.scenario.goal.position(), c);
  EXPECT_TRUE(blocked) << "the straight line from start to goal must cross an obstacle";

  const auto& p = spec.params;
  const double bound = core::proposition3Bound(p.guidance.lambda_a, p.guidance.k, p.pilot.speed);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    spec.seed = seed;
    const io::EpisodeSummary s = sim::runEpisode(spec);
    SCOPED_TRACE("planner seed " + std::to_string(seed));
    EXPECT_TRUE(s.reached_goal) << io::toString(s.outcome) << " at " << s.duration_s << " s";
    EXPECT_FALSE(s.collided);
    EXPECT_GT(s.min_clearance, 0.0);
    EXPECT_LE(s.final_goal_distance, p.pilot.stop_distance + 1e-9);
    EXPECT_GE(s.min_obstacle_distance, bound);
    RecordProperty("min_obstacle_distance_seed" + std::to_string(seed), std::to_string(s.min_obstacle_distance));
  }
}

INSTANTIATE_TEST_SUITE_P(BothScenariosBothPlants, Showcase,
                         ::testing::Values(Case{"showcase_gap", "kinematic"}, Case{"showcase_gap", "mujoco"},
                                           Case{"showcase_slalom", "kinematic"},
                                           Case{"showcase_slalom", "mujoco"}),
                         [](const auto& info) {
                           return std::string(info.param.scenario) + "_" + info.param.plant;
                         });

namespace {

struct Logged {
  std::string log;
  io::EpisodeSummary summary;
};

Logged runLogged(const io::EpisodeSpec& spec, bool skip, const std::filesystem::path& dir) {
  auto plant = sim::makePlant(spec);
  auto op = sim::makeOperator(spec);
  auto planner = sim::makePlanner(spec);
  sim::EpisodeOptions opt;
  opt.seed = spec.seed;
  opt.skip_discarded_plans = skip;
  sim::EpisodeRunner runner(spec.params, *plant, *op, *planner, spec.scenario, opt);
  io::prepareOutputDir(dir);
  Logged out;
  {
    io::CsvLogWriter log(dir / "log.csv");
    runner.addObserver(&log);
    out.summary = runner.run();
  }
  std::ifstream in(dir / "log.csv", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  out.log = ss.str();
  return out;
}

}  // namespace

// The deterministic schedule skips plans whose path Algorithm 2 would discard
// (GuidanceController::mayTakeNewPath). The claim: the episode is the same,
// force update for force update; only the planner runs less. With
// planner.warm_start the plans start from the guidance's P, which a skipped
// plan would not have changed: the claim holds there too.
struct ScheduleCase {
  double gap;
  bool warm;
  bool event = false;  ///< sim.replan: event
};
class Schedule : public ::testing::TestWithParam<ScheduleCase> {};

TEST_P(Schedule, SkippingDiscardedPlansChangesNothingButThePlanCount) {
  core::Params params = config::loadParams(std::string(CONAV_SOURCE_DIR) + "/configs/paper.yaml");
  params.planner.optimality_gap = GetParam().gap;  // 0: every plan runs the tree (re-parented goal nodes and all)
  params.planner.warm_start = GetParam().warm ? core::Switch::On : core::Switch::Off;
  params.sim.replan = GetParam().event ? core::ReplanMode::Event : core::ReplanMode::Periodic;
  std::vector<io::EpisodeSpec> specs;
  for (const char* name : {"showcase_gap", "showcase_slalom"})
    for (const char* plant : {"kinematic", "mujoco"}) {
      io::EpisodeSpec spec;
      spec.params = params;
      spec.scenario =
          io::loadScenario(std::string(CONAV_SOURCE_DIR) + "/configs/scenarios/" + name + ".yaml", params);
      spec.plant = io::parsePlant(plant);
      specs.push_back(spec);
    }
  for (std::uint64_t seed : {3, 17, 91}) {  // random paper-protocol scenes
    io::EpisodeSpec spec;
    spec.params = params;
    spec.scenario = io::randomScenario(seed, params);
    spec.seed = seed;
    specs.push_back(spec);
  }
  const std::filesystem::path dir =
      std::filesystem::path(testing::TempDir()) /
      ("conav_schedule_" + std::to_string(GetParam().gap > 0.0) + std::to_string(GetParam().warm) +
       std::to_string(GetParam().event));
  int planned_all = 0, planned_needed = 0;
  for (const io::EpisodeSpec& spec : specs) {
    SCOPED_TRACE(spec.scenario.source + " on " + io::name(spec.plant));
    const Logged all = runLogged(spec, false, dir / "all"), needed = runLogged(spec, true, dir / "needed");
    ASSERT_GT(all.log.size(), 1000u);
    EXPECT_EQ(all.log, needed.log);
    EXPECT_EQ(all.summary.steps, needed.summary.steps);
    EXPECT_LE(needed.summary.plans, all.summary.plans);
    planned_all += all.summary.plans;
    planned_needed += needed.summary.plans;
  }
  EXPECT_LT(planned_needed, planned_all);
  RecordProperty("plans_every_tick", planned_all);
  RecordProperty("plans_needed", planned_needed);
  std::printf("optimality gap %g, warm start %d, plans: %d on every tick, %d needed\n", GetParam().gap,
              GetParam().warm, planned_all, planned_needed);
}

INSTANTIATE_TEST_SUITE_P(OptimalityGap, Schedule,
                         ::testing::Values(ScheduleCase{0.0, false}, ScheduleCase{0.02, false}, ScheduleCase{0.02, true},
                                           ScheduleCase{0.02, true, true}),
                         [](const auto& info) {
                           return std::string(info.param.gap == 0.0 ? "gap0" : "gap002") +
                                  (info.param.warm ? "_warm" : "") + (info.param.event ? "_event" : "");
                         });
