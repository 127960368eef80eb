// The paper-protocol sweeps at the scale CI can afford, for configs/paper.yaml
// (the 10,000-trial ones and their figures are in docs/safety.md).
#include <gtest/gtest.h>

#include <string>

#include "conav/config/params_yaml.hpp"
#include "conav/experiment/batch.hpp"

using namespace conav;

namespace {

core::Params paperYaml() { return config::loadParams(std::string(CONAV_SOURCE_DIR) + "/configs/paper.yaml"); }

}  // namespace

// The acceptance sweep CI can afford: 1000 paper-protocol trials on eq. 8's plant, no collision, no deadlock.
TEST(SafetySweep, ThousandKinematicTrialsWithoutCollision) {
  experiment::BatchSpec spec;
  spec.params = paperYaml();
  spec.meta.trials = 1000;
  spec.meta.trajectory_period = 0.0;
  const experiment::BatchAggregate a = experiment::aggregate(experiment::runBatch(spec));
  EXPECT_EQ(a.collisions, 0);
  EXPECT_GE(a.reached_goal, 998);
  EXPECT_GT(a.min_obstacle_distance, spec.params.robot.radius);
  EXPECT_EQ(a.standstills_over_10s, 0);
}

// The deadlock detector on the wide protocol (radii up to 1 m): no episode of its first 200 seeds keeps the
// robot within 5 cm of one spot for more than 10 s.
TEST(SafetySweep, WideProtocolHasNoDeadlock) {
  experiment::BatchSpec spec;
  spec.params = paperYaml();
  spec.params.protocol = core::protocolPreset("wide");
  spec.meta.trials = 200;
  spec.meta.trajectory_period = 0.0;
  const experiment::BatchResult b = experiment::runBatch(spec);
  for (const experiment::TrialResult& t : b.trials)
    EXPECT_LE(t.summary.longest_standstill_s, 10.0) << "seed " << t.summary.seed;
  const experiment::BatchAggregate a = experiment::aggregate(b);
  EXPECT_EQ(a.standstills_over_10s, 0);
  EXPECT_EQ(a.collisions, 0);
  EXPECT_EQ(b.meta.protocol, "wide");
}
