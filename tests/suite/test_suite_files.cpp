// Regression suites' files (conav_suite_files, without the simulation): the suite file's rules, suite.json
// read back, and the comparison's rules on hand-made metrics.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <unistd.h>

#include "conav/suite/suite.hpp"
#include "support/files.hpp"
#include "suite/suite_fixtures.hpp"

namespace fs = std::filesystem;
using namespace conav;
using conav::test::slurp;
using json = nlohmann::json;

using conav::test::kThreeCases;
using conav::test::tmp;
using conav::test::writeSuite;

namespace {

std::string problem(const std::string& body) {
  try {
    suite::loadSuite(writeSuite("bad.yaml", body), "", {});
  } catch (const suite::SuiteError& e) {
    return e.what();
  }
  return "";
}

suite::CaseMetrics reached(const std::string& name, double time, double closest) {
  suite::CaseMetrics m;
  m.name = name;
  m.outcome = "reached_goal";
  m.reached_goal = true;
  m.duration_s = m.time_to_goal_s = time;
  m.closest_approach_m = closest;
  m.final_goal_distance_m = 0.25;
  m.max_force = 3.0;
  m.plans = 50;
  return m;
}

}  // namespace

TEST(SuiteFile, CasesExpandPerPlantAndTakeTheirOwnOverrides) {
  const suite::Suite s = suite::loadSuite(
      writeSuite("expand.yaml", "set: {guidance.k: 4}\ntolerances: {closest_approach_m: 0.01}\ncases:\n"
                                "  - {name: gap, scenario: " CONAV_SOURCE_DIR "/configs/scenarios/showcase_gap.yaml, "
                                "plants: [kinematic, mujoco], seed: 5}\n"
                                "  - {name: wide, random: 864, protocol: wide, set: {guidance.c_min: 0.2}}\n"),
      "", {"sim.timeout=30"});
  ASSERT_EQ(s.cases.size(), 3u);
  EXPECT_EQ(s.cases[0].name, "gap-kinematic");
  EXPECT_EQ(s.cases[1].name, "gap-mujoco");
  EXPECT_EQ(s.cases[1].spec.plant, io::PlantKind::Mujoco);
  EXPECT_EQ(s.cases[0].spec.seed, 5u);
  EXPECT_EQ(s.cases[0].spec.params.guidance.k, 4.0);       // the suite's set
  EXPECT_EQ(s.cases[0].spec.params.sim.timeout, 30.0);     // --set, after the suite's
  EXPECT_EQ(s.cases[2].spec.seed, 864u);                   // a random scene seeds its planner as conav run does
  EXPECT_EQ(s.cases[2].scene, "random seed 864");
  EXPECT_EQ(s.cases[2].spec.params.guidance.c_min, 0.2);   // the case's own
  EXPECT_EQ(s.cases[0].spec.params.guidance.c_min, s.params.guidance.c_min);
  EXPECT_EQ(s.tolerances.closest_approach_m, 0.01);
  EXPECT_EQ(s.tolerances.time_to_goal_s, suite::Tolerances{}.time_to_goal_s);
  // The wide protocol's scene of seed 864 is not the paper protocol's.
  EXPECT_NE(s.cases[2].spec.scenario.obstacles.front().radius,
            io::randomScenario(864, s.params).obstacles.front().radius);
}

TEST(SuiteFile, BadInputNamesTheCaseAndTheRule) {
  const std::string gap = CONAV_SOURCE_DIR "/configs/scenarios/showcase_gap.yaml";
  // Each suite file and a piece of the message that refuses it.
  const std::pair<std::string, const char*> bad[] = {
      {"cases: []\n", "non-empty list"},
      {"cases:\n  - {name: a, random: 1, scenario: " + gap + "}\n", "one of `scenario: FILE`"},
      {"cases:\n  - {name: a, random: 1}\n  - {name: a, random: 2}\n", "a second case named 'a'"},
      {"cases:\n  - {name: a, random: 1, plant: wheelchair}\n", "plant: 'wheelchair'"},
      {"cases:\n  - {name: 'a b', random: 1}\n", "it names a folder"},
      {"cases:\n  - {name: a, random: -3}\n", "not a whole number"},
      {"cases:\n  - {name: a, random: 1, set: {guidance.kk: 3}}\n", "case a: "},
      {"cases:\n  - {name: a, scenario: " + gap + ", protocol: wide}\n", "needs `random: SEED`"},
      {"video: sometimes\ncases:\n  - {name: a, random: 1}\n", "expected changed, all or none"},
      {"tolerances: {closest: 1}\ncases:\n  - {name: a, random: 1}\n", "unknown key 'closest'"},
      {"cases:\n  - {name: a, scenario: nowhere.yaml}\n", "nowhere.yaml"},
  };
  for (const auto& [yaml, message] : bad) EXPECT_NE(problem(yaml).find(message), std::string::npos) << yaml;
}

TEST(SuiteCompare, ToleranceOutcomeAndDirection) {
  suite::SuiteResult base, now;
  base.cases = {reached("same", 5.0, 0.20), reached("closer", 5.0, 0.20), reached("faster", 6.0, 0.20),
                reached("arrives", 5.0, 0.20), reached("gone", 5.0, 0.2)};
  base.cases[3].outcome = "timeout";
  base.cases[3].reached_goal = false;
  base.cases[3].time_to_goal_s = -1.0;
  now.cases = {reached("same", 5.04, 0.204), reached("closer", 5.0, 0.19), reached("faster", 5.0, 0.20),
               reached("arrives", 9.0, 0.05), reached("new", 5.0, 0.2)};
  const suite::Tolerances tol;  // 0.05 s, 0.005 m
  const suite::Comparison c = suite::compare(base, now, tol);
  auto find = [&](const std::string& n) -> const suite::CaseComparison& {
    for (const auto& k : c.cases)
      if (k.name == n) return k;
    throw std::runtime_error("no case " + n);
  };
  EXPECT_EQ(find("same").change, suite::Change::Unchanged);       // within the tolerances
  EXPECT_EQ(find("closer").change, suite::Change::Regression);    // 1 cm closer to an obstacle
  EXPECT_EQ(find("faster").change, suite::Change::Improvement);   // 1 s sooner
  EXPECT_EQ(find("arrives").change, suite::Change::Improvement);  // a new outcome decides alone
  EXPECT_EQ(find("gone").change, suite::Change::Missing);
  EXPECT_EQ(find("new").change, suite::Change::Added);
  EXPECT_EQ(c.cases.front().name, "closer");  // regressions first
  EXPECT_EQ(c.regressions, 1);
  EXPECT_EQ(c.missing, 1);
  EXPECT_EQ(c.exitCode(), 1);
  for (const auto& m : find("closer").metrics)
    if (m.metric == "closest_approach_m") {
      EXPECT_TRUE(m.worse);
      EXPECT_EQ(m.baseline, "0.2000");
      EXPECT_EQ(m.now, "0.1900");
    }
  // Without the regression and the missing case nothing fails.
  now.cases[1].closest_approach_m = 0.2;
  now.cases.push_back(reached("gone", 5.0, 0.2));
  EXPECT_EQ(suite::compare(base, now, tol).exitCode(), 0);
  // A collision after an arrival is a regression whatever else improved.
  now.cases[0].outcome = "collided";
  now.cases[0].reached_goal = false;
  now.cases[0].closest_approach_m = 0.5;
  EXPECT_EQ(suite::compare(base, now, tol).regressions, 1);
}

TEST(SuiteCompare, NonFiniteMetricsSurviveSuiteJsonAndADivergedRunRegresses) {
  suite::SuiteResult base;
  base.cases = {reached("open", 5.0, std::numeric_limits<double>::infinity()), reached("diverges", 5.0, 0.2)};
  const fs::path file = tmp("nonfinite.json");
  std::ofstream(file) << suite::suiteJson(base);
  const suite::SuiteResult back = suite::readSuiteResult(file);
  ASSERT_EQ(back.cases.size(), 2u);
  EXPECT_TRUE(std::isinf(back.cases[0].closest_approach_m));  // no obstacle: "inf", not null
  suite::SuiteResult now = back;
  now.cases[1].max_force = std::nan("");
  std::ofstream(file) << suite::suiteJson(now);
  now = suite::readSuiteResult(file);
  EXPECT_TRUE(std::isnan(now.cases[1].max_force));
  const suite::Comparison c = suite::compare(back, now, suite::Tolerances{});
  EXPECT_EQ(c.regressions, 1);
  EXPECT_EQ(c.cases.front().name, "diverges");
  EXPECT_EQ(c.unchanged, 1);  // inf against inf is no change
  // Names from a file name folders: one that would leave the comparison's folder is refused.
  std::string text = suite::suiteJson(base);
  text.replace(text.find("\"open\""), 6, "\"../x\"");
  std::ofstream(file) << text;
  EXPECT_THROW(suite::readSuiteResult(file), suite::SuiteError);
}
