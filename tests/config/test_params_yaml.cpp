#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "conav/config/params_yaml.hpp"

#include "support/errors.hpp"
#include "support/paper_values.hpp"

using namespace conav;

using conav::test::mentions;

namespace {
// The problems of a YAML text, or an empty list when it parses.
std::vector<std::string> problemsOf(const std::string& yaml) {
  return test::problemsOf<config::ConfigError>([&] { config::parseParams(yaml, "test.yaml"); });
}
}  // namespace

TEST(ParamsYaml, PaperConfigLoadsWithPaperValues) {
  const core::Params p = config::loadParams(CONAV_SOURCE_DIR "/configs/paper.yaml");
  // The paper's own values (Sections III, V, VI).
  EXPECT_DOUBLE_EQ(p.control_law.k_phi, 6.0);
  EXPECT_DOUBLE_EQ(p.control_law.k_delta, 3.0);
  test::expectPaperGuidance(p);
  EXPECT_DOUBLE_EQ(p.pilot.speed, 1.0);
}

TEST(ParamsYaml, PaperConfigSetsEveryParameter) {
  // Every key of the table appears in configs/paper.yaml, so each choice is documented there: read on top
  // of a base where every value breaks a rule, a key the file leaves out stays broken and fails validation.
  core::Params poisoned;
  for (const auto& info : core::paramTable()) info.set(poisoned, -12345.0);
  std::ifstream in(CONAV_SOURCE_DIR "/configs/paper.yaml");
  std::stringstream text;
  text << in.rdbuf();
  try {
    config::parseParams(text.str(), CONAV_SOURCE_DIR "/configs/paper.yaml", poisoned);  // its robot_profile beside it
  } catch (const config::ConfigError& e) {
    FAIL() << e.what();
  }
  EXPECT_THROW(config::parseParams("guidance:\n  k: 3.0\n", "one key", poisoned), config::ConfigError);
}

TEST(ParamsYaml, DumpRoundTrips) {
  core::Params p;
  p.guidance.k = 3.25;
  p.planner.iterations = 777;
  p.planner.psi = 1.0 / 3.0;
  const core::Params q = config::parseParams(config::dumpParams(p));
  for (const auto& info : core::paramTable())
    EXPECT_EQ(core::paramValue(p, info), core::paramValue(q, info)) << info.key;
}

TEST(ParamsYaml, EmptyFileGivesDefaults) { EXPECT_TRUE(problemsOf("").empty()); }

TEST(ParamsYaml, UnknownKeyIsAnErrorWithSuggestion) {
  const auto p = problemsOf("guidance:\n  kk: 3.0\n");
  EXPECT_TRUE(mentions(p, "unknown key 'guidance.kk'", "did you mean 'guidance.k'"));
  EXPECT_TRUE(mentions(p, "line 2"));
}

TEST(ParamsYaml, UnknownGroupIsAnError) {
  EXPECT_TRUE(mentions(problemsOf("guidence:\n  k: 3.0\n"), "unknown group 'guidence'"));
  EXPECT_TRUE(mentions(problemsOf("{robot: 1}: 2\n"), "a key must be a plain name, not a map", "line 1"));
  EXPECT_TRUE(mentions(problemsOf("guidance:\n  [k, d]: 3.0\n"), "guidance: a key must be a plain name, not a list"));
}

TEST(ParamsYaml, NonNumberIsAnError) {
  EXPECT_TRUE(mentions(problemsOf("guidance:\n  k: three\n"), "guidance.k", "expected a number"));
  EXPECT_TRUE(mentions(problemsOf("guidance:\n  k: [1, 2]\n"), "guidance.k", "expected a number"));
}

TEST(ParamsYaml, IntegerParameterRejectsFractions) {
  EXPECT_TRUE(mentions(problemsOf("planner:\n  iterations: 10.5\n"), "planner.iterations", "integer"));
}

TEST(ParamsYaml, NanIsCaughtByValidation) {
  EXPECT_TRUE(mentions(problemsOf("robot:\n  radius: .nan\n"), "robot.radius", "finite"));
}

TEST(ParamsYaml, RuleViolationsNameTheKey) {
  const auto p = problemsOf("guidance:\n  k: 1.0\nplanner:\n  lambda_sf_obs: 0.05\n");
  EXPECT_TRUE(mentions(p, "guidance.k = 1", "Proposition 3"));
  EXPECT_TRUE(mentions(p, "planner.lambda_sf_obs = 0.05", "v_max dt + R"));
}

TEST(ParamsYaml, MalformedYamlAndMissingFile) {
  EXPECT_TRUE(mentions(problemsOf("guidance: {k: 3"), "not valid YAML"));
  EXPECT_TRUE(mentions(problemsOf("- 1\n- 2\n"), "top level"));
  const std::string missing =
      test::errorOf<config::ConfigError>([] { config::loadParams("/nonexistent/conav.yaml"); });
  EXPECT_NE(missing.find("/nonexistent/conav.yaml"), std::string::npos) << missing;
}

TEST(ParamsYaml, ChoicesByName) {
  const core::Params p = config::parseParams("guidance:\n  fc_combine: sum\nsupervisor:\n  mode: speed_limit\n");
  EXPECT_EQ(p.guidance.fc_combine, core::FcCombine::Sum);
  EXPECT_EQ(p.supervisor.mode, core::SupervisorMode::SpeedLimit);
  EXPECT_EQ(config::parseParams(config::dumpParams(p)).guidance.fc_combine, core::FcCombine::Sum);
  EXPECT_TRUE(mentions(problemsOf("guidance:\n  fc_combine: add\n"), "guidance.fc_combine",
                       "expected one of single, sum, got 'add'"));
  EXPECT_TRUE(mentions(problemsOf("guidance:\n  fc_combine: 1\n"), "guidance.fc_combine", "expected one of"));
}

TEST(ParamsYaml, PaperDepartureSwitchesByName) {
  EXPECT_EQ(test::departureSwitches(core::Params{}),
            std::make_tuple(core::EdgeCost::ArcLength, core::Switch::On, core::Switch::On, core::GoalExtensionTest::Inflated,
                            core::PathComparison::Remaining, core::NewPathOffer::Once));
  const core::Params p = config::parseParams(
      "planner:\n  edge_cost: eq5\n  direct_first: off\n  start_relaxation: off\n  goal_extension_test: obstacle\n"
      "guidance:\n  path_comparison: total\n  new_path_offer: until_taken\n");
  test::expectPaperSwitches(p);
  test::expectPaperSwitches(config::parseParams(config::dumpParams(p)));  // and back through the YAML
  // A bad value names the key and the accepted names.
  const struct {
    const char *yaml, *key, *message;
  } bad[] = {
      {"planner:\n  edge_cost: euclid\n", "planner.edge_cost", "expected one of arc_length, eq5, got 'euclid'"},
      {"planner:\n  direct_first: yes\n", "planner.direct_first", "expected one of off, on"},
      {"planner:\n  start_relaxation: 2\n", "planner.start_relaxation", "expected one of off, on"},
      {"planner:\n  goal_extension_test: inside\n", "planner.goal_extension_test",
       "expected one of inflated, obstacle"},
      {"guidance:\n  path_comparison: shorter\n", "guidance.path_comparison", "expected one of remaining, total"},
      {"guidance:\n  new_path_offer: always\n", "guidance.new_path_offer", "expected one of once, until_taken"},
  };
  for (const auto& b : bad) EXPECT_TRUE(mentions(problemsOf(b.yaml), b.key, b.message)) << b.yaml;
}

// sim.replan: event checks its triggers once per sim.replan_period, so its maximum period may not be shorter;
// a periodic schedule ignores the key (the paper's 0.6 s period needs no other change).
TEST(ParamsYaml, ReplanMaxPeriodIsCheckedOnlyForEventReplanning) {
  EXPECT_TRUE(mentions(problemsOf("sim:\n  replan: event\n  replan_period: 0.2\n  replan_max_period: 0.1\n"),
                       "sim.replan_max_period", "must be >= sim.replan_period"));
  EXPECT_TRUE(problemsOf("sim:\n  replan_period: 0.6\n").empty());
  EXPECT_TRUE(mentions(problemsOf("sim:\n  replan: sometimes\n"), "sim.replan", "expected one of periodic, event"));
  EXPECT_TRUE(mentions(problemsOf("sim:\n  integrator: rk4\n"), "sim.integrator", "expected one of implicit, euler"));
}

TEST(ParamsYaml, LatencyKeysAreValidated) {
  const core::Params p = config::parseParams("latency:\n  plan_min: 0.3\n  plan_max: 0.6\n  force_rate: 350\n");
  EXPECT_DOUBLE_EQ(p.latency.plan_min, 0.3);
  EXPECT_DOUBLE_EQ(p.latency.force_rate, 350.0);
  EXPECT_TRUE(p.latency.any());
  EXPECT_FALSE(core::Params{}.latency.any());
  EXPECT_TRUE(mentions(problemsOf("latency:\n  plan_min: 0.5\n  plan_max: 0.3\n"), "latency.plan_max",
                       "must be >= latency.plan_min"));
  EXPECT_TRUE(mentions(problemsOf("latency:\n  force_rate: 2000\n"), "latency.force_rate", "1 / sim.dt"));
  EXPECT_TRUE(mentions(problemsOf("latency:\n  pose_dropout: 1\n"), "latency.pose_dropout", "must be < 1"));
  EXPECT_TRUE(mentions(problemsOf("latency:\n  command_delay: -0.1\n"), "latency.command_delay", "must be >= 0"));
  EXPECT_TRUE(mentions(problemsOf("latency:\n  pose_delay: 20\n"), "latency.pose_delay", "<= 10 s"));
  EXPECT_TRUE(mentions(problemsOf("latency:\n  pose_rat: 100\n"), "latency.pose_rat", "latency.pose_rate"));
}

TEST(ParamsYaml, OverridesAreValidatedLikeTheFile) {
  core::Params p = config::loadParams(CONAV_SOURCE_DIR "/configs/paper.yaml");
  config::applyOverrides(p, {"guidance.k=4", "planner.search_area=box", "guidance.k=5"});
  EXPECT_DOUBLE_EQ(p.guidance.k, 5.0);  // in order: the last one wins
  EXPECT_EQ(p.planner.search_area, core::SearchAreaMode::Box);
  auto problems = [&](std::vector<std::string> sets) {
    core::Params q = p;
    try {
      config::applyOverrides(q, sets);
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(e.source(), "--set");
      return e.problems();
    }
    return std::vector<std::string>{};
  };
  EXPECT_TRUE(mentions(problems({"guidance.kk=4"}), "unknown key 'guidance.kk'", "did you mean 'guidance.k'"));
  EXPECT_TRUE(mentions(problems({"guidance.k"}), "'guidance.k'", "KEY=VALUE"));
  EXPECT_TRUE(mentions(problems({"guidance.k=four"}), "guidance.k", "expected a number"));
  EXPECT_TRUE(mentions(problems({"planner.iterations=1.5"}), "planner.iterations", "integer"));
  EXPECT_TRUE(mentions(problems({"guidance.k=1"}), "guidance.k = 1", "Proposition 3"));
}

// docs/parameters.md documents every key of the table.
TEST(ParamsYaml, EveryKeyIsInTheParametersDoc) {
  std::ifstream in(CONAV_SOURCE_DIR "/docs/parameters.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  ASSERT_FALSE(doc.empty());
  for (const auto& info : core::paramTable())
    EXPECT_NE(doc.find("| `" + std::string(info.key) + "` |"), std::string::npos) << info.key;
}

// Values far outside any physical range (a unit mistake) are named errors.
TEST(ParamsYaml, OutOfPhysicalRangeIsNamed) {
  EXPECT_TRUE(mentions(problemsOf("sim:\n  timeout: 1e9\n"), "sim.timeout", "a day"));
  EXPECT_TRUE(mentions(problemsOf("robot:\n  radius: 5000\n"), "robot.radius", "1 km"));
  EXPECT_TRUE(mentions(problemsOf("pilot:\n  speed: 1000\n"), "pilot.speed", "100 m/s"));
  EXPECT_TRUE(mentions(problemsOf("guidance:\n  k: 1e9\n"), "guidance.k", "1e+06"));
  EXPECT_TRUE(problemsOf("sim:\n  timeout: 3600\n").empty());
}
