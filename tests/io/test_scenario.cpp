#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "conav/core/obstacles.hpp"
#include "conav/io/scenario.hpp"

#include "support/errors.hpp"

using namespace conav;

using conav::test::mentions;

namespace {
std::vector<std::string> problemsOf(const std::string& yaml) {
  return test::problemsOf<io::ScenarioError>([&] { io::parseScenario(yaml, core::Params{}, "s.yaml"); });
}
const char* kGood = "start: [0, 0, 0]\ngoal: [3, 0, 0]\nobstacles:\n  - {x: 1.5, y: 0.1, radius: 0.3}\n";
}  // namespace

TEST(Scenario, ParsesTheSchema) {
  const io::Scenario s = io::parseScenario(std::string(kGood) + "arena: {xmin: -1, xmax: 4, ymin: -2, ymax: 2}\n",
                                             core::Params{});
  EXPECT_DOUBLE_EQ(s.goal.x, 3.0);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_DOUBLE_EQ(s.obstacles[0].radius, 0.3);
  ASSERT_TRUE(s.arena.has_value());
  EXPECT_DOUBLE_EQ(s.arena->ymax, 2.0);
}

TEST(Scenario, DumpRoundTrips) {
  const io::Scenario s = io::randomScenario(17, core::Params{});
  const io::Scenario t = io::parseScenario(io::dumpScenario(s), core::Params{});
  EXPECT_EQ(s.start.x, t.start.x);
  EXPECT_EQ(s.goal.theta, t.goal.theta);
  ASSERT_EQ(s.obstacles.size(), t.obstacles.size());
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) EXPECT_EQ(s.obstacles[i].radius, t.obstacles[i].radius);
}

TEST(Scenario, MissingKeys) {
  EXPECT_TRUE(mentions(problemsOf("goal: [3, 0, 0]\nobstacles: []\n"), "missing key 'start'"));
  EXPECT_TRUE(mentions(problemsOf("start: [0, 0, 0]\ngoal: [3, 0, 0]\n"), "missing key 'obstacles'"));
  EXPECT_TRUE(mentions(problemsOf("start: [0,0,0]\ngoal: [3,0,0]\nobstacles: [{x: 1, radius: 0.2}]\n"),
                       "obstacles[0]", "missing key 'y'"));
}

TEST(Scenario, UnknownKeys) {
  EXPECT_TRUE(mentions(problemsOf(std::string(kGood) + "goal_list: [1, 1, 0]\n"), "unknown key 'goal_list'"));
  EXPECT_TRUE(mentions(problemsOf("start: [0,0,0]\ngoal: [3,0,0]\nobstacles: [{x: 1, y: 1, r: 0.2, radius: 0.2}]\n"),
                       "obstacles[0]", "unknown key 'r'"));
  // A map or a list where a key belongs is legal YAML and gets the same kind of problem, not an exception.
  EXPECT_TRUE(mentions(problemsOf("start: [0,0,0]\ngoal: [3,0,0]\nobstacles:\n  - {x: 1, y: 1, radius}:\n"),
                       "obstacles[0]", "a key must be a plain name, not a map"));
  EXPECT_TRUE(mentions(problemsOf(std::string(kGood) + "[a, b]: 1\n"), "not a list"));
}

TEST(Scenario, StartInsideObstacle) {
  EXPECT_TRUE(mentions(problemsOf("start: [1.5, 0, 0]\ngoal: [3, 0, 0]\nobstacles: [{x: 1.5, y: 0, radius: 0.3}]\n"),
                       "start is", "robot.radius"));
}

TEST(Scenario, NegativeRadiusAndNaN) {
  EXPECT_TRUE(mentions(problemsOf("start: [0,0,0]\ngoal: [3,0,0]\nobstacles: [{x: 1, y: 1, radius: -0.2}]\n"),
                       "obstacles[0].radius = -0.2", "> 0"));
  EXPECT_TRUE(mentions(problemsOf("start: [.nan, 0, 0]\ngoal: [3,0,0]\nobstacles: []\n"), "start", "finite"));
  EXPECT_TRUE(mentions(problemsOf("start: [0, 0]\ngoal: [3,0,0]\nobstacles: []\n"), "start", "[x, y, theta]"));
  EXPECT_TRUE(mentions(problemsOf("start: [0, zero, 0]\ngoal: [3,0,0]\nobstacles: []\n"), "start[1]", "number"));
}

TEST(Scenario, OutOfPhysicalRangeIsNamed) {
  EXPECT_TRUE(mentions(problemsOf("start: [1e300, 0, 0]\ngoal: [3,0,0]\nobstacles: []\n"), "start", "1000 m"));
  EXPECT_TRUE(mentions(problemsOf("start: [0,0,0]\ngoal: [0, -2000, 0]\nobstacles: []\n"), "goal", "1000 m"));
  EXPECT_TRUE(mentions(problemsOf("start: [0,0,0]\ngoal: [3,0,0]\nobstacles: [{x: 1, y: 5000, radius: 0.2}]\n"),
                       "obstacles[0]", "1000 m"));
  EXPECT_TRUE(mentions(problemsOf("start: [0,0,0]\ngoal: [3,0,0]\nobstacles: [{x: 500, y: 500, radius: 150}]\n"),
                       "obstacles[0].radius = 150", "<= 100 m"));
  EXPECT_TRUE(problemsOf("start: [-900,0,0]\ngoal: [900,0,0]\nobstacles: [{x: 0, y: 0, radius: 99}]\n").empty());
}

TEST(Scenario, MalformedYaml) { EXPECT_TRUE(mentions(problemsOf("start: [0, 0"), "not valid YAML")); }

TEST(Scenario, RandomFollowsThePaperProtocol) {
  const core::Params params;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const io::Scenario s = io::randomScenario(seed, params);
    ASSERT_EQ(s.obstacles.size(), 5u);
    EXPECT_GE((s.goal.position() - s.start.position()).norm(), 3.0);
    for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
      const auto& c = s.obstacles[i];
      EXPECT_GE(core::distanceToEdge(s.start.position(), c), params.guidance.lambda_a);
      EXPECT_GE(core::distanceToEdge(s.goal.position(), c), params.guidance.lambda_a);
      EXPECT_GE(c.radius, 0.2);
      EXPECT_LE(c.radius, 0.5);
      EXPECT_GE(c.center.x() - c.radius, s.arena->xmin);
      EXPECT_LE(c.center.y() + c.radius, s.arena->ymax);
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_GE((c.center - s.obstacles[j].center).norm(), c.radius + s.obstacles[j].radius);
    }
    EXPECT_TRUE(io::checkScenario(s, params).empty());
  }
}

TEST(Scenario, RandomIsDeterministicPerSeed) {
  const io::Scenario a = io::randomScenario(99, core::Params{}), b = io::randomScenario(99, core::Params{}),
                      c = io::randomScenario(100, core::Params{});
  EXPECT_EQ(io::dumpScenario(a), io::dumpScenario(b));
  EXPECT_NE(io::dumpScenario(a), io::dumpScenario(c));
}

TEST(Scenario, PaperProtocolDrawsTheScenesItAlwaysDrew) {
  // Seed 3042 as the generator drew it before the protocol became a config section (its failure in the
  // 10,000-trial sweep is docs/safety.md's first case): the paper preset must not move it.
  const io::Scenario s = io::randomScenario(3042, core::Params{});
  EXPECT_EQ(s.protocol, "paper");
  EXPECT_DOUBLE_EQ(s.start.x, 2.192942464871293);
  EXPECT_DOUBLE_EQ(s.start.theta, 1.5282190057433271);
  EXPECT_DOUBLE_EQ(s.goal.y, 2.3992880859942316);
  ASSERT_EQ(s.obstacles.size(), 5u);
  EXPECT_DOUBLE_EQ(s.obstacles[0].center.x(), 0.21172945611469141);
  EXPECT_DOUBLE_EQ(s.obstacles[4].radius, 0.3236028987020827);
  EXPECT_DOUBLE_EQ(s.arena->xmax, 2.5);
}

TEST(Scenario, WideProtocolDrawsLargerObstaclesInALargerArena) {
  core::Params params;
  params.protocol = core::protocolPreset("wide");
  double largest = 0.0;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const io::Scenario s = io::randomScenario(seed, params);
    EXPECT_EQ(s.protocol, "wide");
    EXPECT_DOUBLE_EQ(s.arena->xmin, -3.0);
    EXPECT_DOUBLE_EQ(s.arena->ymax, 3.0);
    for (const auto& c : s.obstacles) {
      EXPECT_LE(c.radius, 1.0);
      EXPECT_GE(core::distanceToEdge(s.start.position(), c), params.guidance.lambda_a);
      largest = std::max(largest, c.radius);
    }
    EXPECT_TRUE(io::checkScenario(s, params).empty());
  }
  EXPECT_GT(largest, 0.9);
  params.protocol.obstacles = 3;
  EXPECT_EQ(core::protocolName(params.protocol), "custom");
  EXPECT_EQ(io::randomScenario(1, params).obstacles.size(), 3u);
  EXPECT_THROW(core::protocolPreset("narrow"), std::invalid_argument);
}

TEST(Scenario, AnArenaTooSmallForTheObstaclesSaysWhatToChange) {
  core::Params params;
  params.protocol.arena_width = params.protocol.arena_height = 1.0;
  params.protocol.min_start_goal = 0.5;
  const std::string what = test::errorOf<io::ScenarioError>([&] { io::randomScenario(1, params); });
  EXPECT_NE(what.find("protocol.arena_width"), std::string::npos) << what;
}

// Goal switches (goals:): beside goal:, each entry a later goal with its switch; instead of goal:, the first
// entry is the goal from the start.
TEST(ScenarioGoals, ParsesBothForms) {
  const io::Scenario s = io::parseScenario(std::string(kGood) +
                                               "goals:\n  - {pose: [0, 2, 1.5], at: 2.5}\n"
                                               "  - {pose: [3, 2, 0], within: 0.75}\n",
                                           core::Params{});
  EXPECT_DOUBLE_EQ(s.goal.x, 3.0);  // the first goal stays `goal`
  ASSERT_EQ(s.switches.size(), 2u);
  EXPECT_DOUBLE_EQ(s.switches[0].goal.y, 2.0);
  EXPECT_DOUBLE_EQ(s.switches[0].at, 2.5);
  EXPECT_TRUE(s.switches[0].timed());
  EXPECT_TRUE(std::isnan(s.switches[0].within));
  EXPECT_DOUBLE_EQ(s.switches[1].within, 0.75);
  EXPECT_FALSE(s.switches[1].timed());
  EXPECT_DOUBLE_EQ(s.finalGoal().x, 3.0);
  EXPECT_DOUBLE_EQ(s.finalGoal().y, 2.0);

  const io::Scenario t = io::parseScenario(
      "start: [0, 0, 0]\nobstacles: []\ngoals:\n  - {pose: [3, 0, 0]}\n  - {pose: [-1, 1, 3], at: 1}\n", core::Params{});
  EXPECT_DOUBLE_EQ(t.goal.x, 3.0);
  ASSERT_EQ(t.switches.size(), 1u);
  EXPECT_DOUBLE_EQ(t.switches[0].goal.theta, 3.0);
  EXPECT_DOUBLE_EQ(t.switches[0].at, 1.0);
  // No switches: the final goal is the goal.
  EXPECT_DOUBLE_EQ(io::parseScenario(kGood, core::Params{}).finalGoal().x, 3.0);
}

TEST(ScenarioGoals, DumpRoundTrips) {
  const io::Scenario s = io::parseScenario(std::string(kGood) +
                                               "goals:\n  - {pose: [0.1, 2.3, 1.25], at: 2.125}\n"
                                               "  - {pose: [3, 2, 0], within: 0.8}\n",
                                           core::Params{}, "two.yaml");
  const io::Scenario t = io::parseScenario(io::dumpScenario(s), core::Params{});
  ASSERT_EQ(t.switches.size(), 2u);
  EXPECT_EQ(t.switches[0].goal.x, 0.1);
  EXPECT_EQ(t.switches[0].goal.theta, 1.25);
  EXPECT_EQ(t.switches[0].at, 2.125);
  EXPECT_TRUE(std::isnan(t.switches[0].within));
  EXPECT_EQ(t.switches[1].within, 0.8);
  const std::string a = io::dumpScenario(s), b = io::dumpScenario(t);
  EXPECT_EQ(a.substr(a.find('\n')), b.substr(b.find('\n')));  // all but the source comment
  // A scene without switches dumps no goals: key (the files written before switches existed stay the same).
  EXPECT_EQ(io::dumpScenario(io::parseScenario(kGood, core::Params{})).find("goals"), std::string::npos);
}

TEST(ScenarioGoals, BadSwitchesAreNamedWithTheirRule) {
  const std::string base = std::string(kGood) + "goals:\n";
  EXPECT_TRUE(mentions(problemsOf(base + "  - {pose: [0, 2, 0], at: 3}\n  - {pose: [3, 2, 0], at: 2}\n"),
                       "goals[1].at = 2: must be greater than goals[0].at = 3", "increase"));
  EXPECT_TRUE(mentions(problemsOf(base + "  - {pose: [0, 2, 0], at: 3}\n  - {pose: [3, 2, 0], at: 3}\n"),
                       "goals[1].at = 3", "greater than"));
  EXPECT_TRUE(mentions(problemsOf(base + "  - {pose: [0, 2, 0], at: .nan}\n"), "goals[0].at = nan", "finite"));
  EXPECT_TRUE(mentions(problemsOf(base + "  - {pose: [0, 2, 0], at: -1}\n"), "goals[0].at = -1", ">= 0"));
  // core::Params{}'s sim.timeout is 60 s: a switch at or after it never fires.
  EXPECT_TRUE(mentions(problemsOf(base + "  - {pose: [0, 2, 0], at: 60}\n"), "goals[0].at = 60", "sim.timeout = 60"));
  EXPECT_TRUE(mentions(problemsOf(base + "  - {pose: [0, 2, 0], within: -0.5}\n"), "goals[0].within = -0.5",
                       "distance >= 0"));
  EXPECT_TRUE(mentions(problemsOf(base + "  - {pose: [0, 2, 0], within: .nan}\n"), "goals[0].within = nan", "finite"));
  EXPECT_TRUE(mentions(problemsOf(base + "  - {pose: [0, 2, 0], within: 0.1}\n"), "goals[0].within = 0.1",
                       "pilot.stop_distance = 0.25"));
  EXPECT_TRUE(mentions(problemsOf(base + "  - {pose: [0, 2, 0], at: 1, within: 1}\n"), "goals[0]", "not both"));
  EXPECT_TRUE(mentions(problemsOf(base + "  - {pose: [0, 2, 0]}\n"), "goals[0]", "missing the switch"));
  EXPECT_TRUE(mentions(problemsOf(base + "  - {pose: [0, 2], at: 1}\n"), "goals[0].pose", "[x, y, theta]"));
  EXPECT_TRUE(mentions(problemsOf(base + "  - {at: 1}\n"), "goals[0]", "missing key 'pose'"));
  EXPECT_TRUE(mentions(problemsOf(base + "  - {pose: [0, 2, 0], at: 1, when: 2}\n"), "goals[0]", "unknown key 'when'"));
  EXPECT_TRUE(mentions(problemsOf(base + "  - {pose: [1.5, 0.1, 0], at: 1}\n"), "goals[0] is", "obstacles[0]"));
  EXPECT_TRUE(mentions(problemsOf(std::string(kGood) + "arena: {xmin: -1, xmax: 4, ymin: -1, ymax: 1}\n" +
                                  "goals:\n  - {pose: [0, 2, 0], at: 1}\n"),
                       "goals[0] lies outside the arena"));
  EXPECT_TRUE(mentions(problemsOf(std::string(kGood) + "goals: []\n"), "goals", "expected a list"));
  // Without goal:, the list's first entry is the goal from the start: the later entries keep their indices.
  EXPECT_TRUE(mentions(problemsOf("start: [0,0,0]\nobstacles: []\ngoals:\n  - {pose: [3,0,0]}\n"
                                  "  - {pose: [0,2,0], at: 4}\n  - {pose: [1,2,0], at: 2}\n"),
                       "goals[2].at = 2", "goals[1].at = 4"));
  EXPECT_TRUE(mentions(problemsOf("start: [0,0,0]\nobstacles: []\ngoals:\n  - {pose: [3,0,0], within: 1}\n"),
                       "goals[0]", "goal from the start"));
  EXPECT_TRUE(problemsOf("start: [0,0,0]\nobstacles: []\ngoals:\n  - {pose: [3,0,0], at: 0}\n").empty());
}

// The protocol's switch: off by default (the scene and its dump unchanged); on, from a stream of its own.
TEST(ScenarioGoals, RandomSwitchesFollowTheProtocolKeys) {
  core::Params params;
  EXPECT_TRUE(io::randomScenario(3042, params).switches.empty());
  params.protocol.goal_switch_probability = 1.0;
  params.protocol.goal_switch_min_time = 1.5;
  params.protocol.goal_switch_max_time = 2.5;
  EXPECT_EQ(core::protocolName(params.protocol), "custom");
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const io::Scenario plain = io::randomScenario(seed, core::Params{}), s = io::randomScenario(seed, params);
    ASSERT_EQ(s.switches.size(), 1u);
    EXPECT_EQ(s.goal.x, plain.goal.x);  // the same scene
    EXPECT_EQ(s.obstacles.back().radius, plain.obstacles.back().radius);
    const io::GoalSwitch& g = s.switches[0];
    EXPECT_GE(g.at, 1.5);
    EXPECT_LE(g.at, 2.5);
    EXPECT_GE((g.goal.position() - s.goal.position()).norm(), params.protocol.goal_switch_min_distance);
    for (const auto& c : s.obstacles) EXPECT_GE(core::distanceToEdge(g.goal.position(), c), params.guidance.lambda_a);
    EXPECT_TRUE(io::checkScenario(s, params).empty());
  }
  params.protocol.goal_switch_probability = 0.25;
  int switched = 0;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) switched += io::randomScenario(seed, params).switches.empty() ? 0 : 1;
  EXPECT_NEAR(switched / 2000.0, 0.25, 0.03);  // binomial σ ≈ 0.0097
  params.protocol.goal_switch_probability = 1.0;
  params.protocol.goal_switch_target = core::GoalSwitchTarget::Start;
  const io::Scenario back = io::randomScenario(7, params);
  ASSERT_EQ(back.switches.size(), 1u);
  EXPECT_EQ(back.switches[0].goal.x, back.start.x);
  EXPECT_EQ(back.switches[0].goal.y, back.start.y);
  EXPECT_NEAR(std::abs(core::wrapAngle(back.switches[0].goal.theta - back.start.theta)), core::kPi, 1e-12);
}

TEST(ScenarioGoals, BadProtocolSwitchKeysAreNamed) {
  auto problems = [](auto edit) {
    core::Params p;
    edit(p.protocol);
    std::vector<std::string> out;
    for (const core::ParamError& e : core::validate(p)) out.push_back(e.message());
    return out;
  };
  EXPECT_TRUE(mentions(problems([](core::ProtocolParams& q) { q.goal_switch_probability = 1.5; }),
                       "protocol.goal_switch_probability = 1.5", "[0, 1]"));
  EXPECT_TRUE(mentions(problems([](core::ProtocolParams& q) { q.goal_switch_probability = -0.1; }),
                       "protocol.goal_switch_probability = -0.1", ">= 0"));
  EXPECT_TRUE(mentions(problems([](core::ProtocolParams& q) { q.goal_switch_max_time = 0.5; }),
                       "protocol.goal_switch_max_time = 0.5", ">= protocol.goal_switch_min_time = 1"));
  EXPECT_TRUE(mentions(problems([](core::ProtocolParams& q) { q.goal_switch_min_distance = std::nan(""); }),
                       "protocol.goal_switch_min_distance", "finite"));
  EXPECT_TRUE(mentions(problems([](core::ProtocolParams& q) {
                         q.goal_switch_probability = 1.0;
                         q.goal_switch_min_distance = 50.0;
                       }),
                       "protocol.goal_switch_min_distance = 50", "diagonal"));
  EXPECT_TRUE(problems([](core::ProtocolParams& q) { q.goal_switch_probability = 1.0; }).empty());
}
