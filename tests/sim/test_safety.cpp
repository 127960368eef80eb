// The safety and liveness mechanisms of configs/paper.yaml, each on the
// smallest scene that showed why it is there (tests/sim/scenarios/), against
// the paper's method (or paper.yaml without the mechanism) on the same scene.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "conav/config/params_yaml.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/io/scenario.hpp"

using namespace conav;

namespace {

const std::string kSource = CONAV_SOURCE_DIR;

core::Params paperYaml() { return config::loadParams(kSource + "/configs/paper.yaml"); }

/// configs/paper.yaml with every f_c key, the search area and the supervisor at the paper's values.
core::Params papersMethod() {
  core::Params p = paperYaml();
  config::applyOverrides(p, {"guidance.fc_reference=nearest", "guidance.fc_lead_time=0", "guidance.fc_merge_gap=0",
                             "guidance.fc_combine=single", "guidance.fc_point=centre", "guidance.fc_tangential=0",
                             "planner.search_area=box", "supervisor.mode=off"});
  return p;
}

sim::EpisodeSummary run(const core::Params& params, const std::string& scene, const std::string& plant,
                        const std::string& op = "pilot") {
  sim::EpisodeSpec spec;
  spec.params = params;
  spec.scenario = io::loadScenario(kSource + "/tests/sim/scenarios/" + scene + ".yaml", params);
  spec.plant = io::parsePlant(plant);
  spec.op = io::parseOperator(op);
  return sim::runEpisode(spec);
}

void expectSafeArrival(const sim::EpisodeSummary& s, double within_s) {
  EXPECT_TRUE(s.reached_goal) << sim::toString(s.outcome) << " after " << s.duration_s << " s";
  EXPECT_FALSE(s.collided);
  EXPECT_LT(s.duration_s, within_s);
  EXPECT_GT(s.min_obstacle_distance, core::Params{}.robot.radius);
}

/// configs/paper.yaml on `scene` reaches the goal safely within `within_s` on both plants.
void expectPaperYamlArrivesOnBothPlants(const std::string& scene, double within_s) {
  for (const char* plant : {"kinematic", "mujoco"}) {
    SCOPED_TRACE(plant);
    expectSafeArrival(run(paperYaml(), scene, plant), within_s);
  }
}

/// configs/paper.yaml without one mechanism (`override`, a --set line).
core::Params paperYamlWith(const std::string& override) {
  core::Params p = paperYaml();
  config::applyOverrides(p, {override});
  return p;
}

}  // namespace

// Every collision of the 10,000-trial kinematic sweep under the paper's f_c was a gap narrower than the robot:
// f_c from the nearer disc turns the robot into the other one. With the gap closed (fc_merge_gap) it pushes
// straight out of it.
TEST(Safety, NarrowGapIsClosed) {
  EXPECT_TRUE(run(papersMethod(), "narrow_gap", "kinematic").collided);
  expectPaperYamlArrivesOnBothPlants("narrow_gap", 20.0);
}

// A pocket of three discs whose gaps are closed on two sides: one obstacle at a time, f_c alternates between
// the two bridges of its corner and the robot stays there; the sum pushes out of the corner.
TEST(Safety, PocketCornerNeedsTheSum) {
  EXPECT_EQ(run(paperYamlWith("guidance.fc_combine=single"), "pocket", "kinematic").outcome, sim::Outcome::Timeout);
  expectPaperYamlArrivesOnBothPlants("pocket", 20.0);
}

// A 1 m disc head-on and symmetric: with the paper's method the kinematic robot stops at the Proposition 3
// equilibrium for the whole minute (the plans fail); configs/paper.yaml resolves to one side.
TEST(Safety, LargeObstacleHeadOnResolvesToOneSide) {
  const sim::EpisodeSummary paper = run(papersMethod(), "large_obstacle", "kinematic");
  EXPECT_EQ(paper.outcome, sim::Outcome::Timeout);
  EXPECT_GT(paper.longest_standstill_s, 50.0);
  for (const char* plant : {"kinematic", "mujoco"}) {
    SCOPED_TRACE(plant);
    const sim::EpisodeSummary s = run(paperYaml(), "large_obstacle", plant);
    expectSafeArrival(s, 15.0);
    EXPECT_LT(s.longest_standstill_s, 2.0);
  }
}

// Starting 0.25 m from the disc, heading straight at its centre: no forward path exists from there, and the
// radial f_c cannot turn the robot; the tangential share at a standstill does.
TEST(Safety, StalledInFrontOfAnObstacleTurnsAside) {
  EXPECT_EQ(run(paperYamlWith("guidance.fc_tangential=0"), "stalled_start", "kinematic").outcome,
            sim::Outcome::Timeout);
  expectPaperYamlArrivesOnBothPlants("stalled_start", 15.0);
}
